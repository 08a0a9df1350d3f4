"""The HTTP API and the page's routes, on a real server: same table as the CLI, errors in words."""

from __future__ import annotations

import io
import json

import pandas as pd
import pytest

from confiner import __version__
from confiner.cli import main
from tests.web._http import post_form, request


def test_health_gives_the_version(server) -> None:
    status, _headers, body = request(server.url + "api/health")
    assert status == 200
    assert json.loads(body) == {"status": "ok", "version": __version__}


def test_api_identify_returns_the_cli_table(server, measurements, cli_results) -> None:
    # The acceptance check: curl -F file=@m.csv .../api/identify == confiner identify m.csv --out
    status, headers, body = post_form(
        server.url + "api/identify", files=[("file", "measurements.csv", measurements.read_bytes())]
    )
    assert status == 200, body
    assert headers["content-type"].startswith("text/csv")
    assert body == cli_results
    frame = pd.read_csv(io.BytesIO(body))
    assert list(frame.columns)[-6:] == [
        "lambda_d",
        "e_cell_pa",
        "e_cell_low_pa",
        "e_cell_high_pa",
        "status",
        "note",
    ]


def test_api_fields_are_the_cli_options(server, measurements, tmp_path) -> None:
    table = pd.read_csv(measurements).drop(columns=["e_gel_kpa"])
    src = tmp_path / "no_gel.csv"
    table.to_csv(src, index=False)
    out = tmp_path / "cli.csv"
    args = ["--e-gel-kpa", "7.5", "--sigma-e-gel-rel", "0.1", "--confidence", "0.9"]
    assert main(["identify", str(src), "--out", str(out), "-q", *args]) == 0
    fields = [("e_gel_kpa", "7.5"), ("sigma_e_gel_rel", "0.1"), ("confidence", "0.9")]
    status, _, body = post_form(
        server.url + "api/identify", fields, [("file", "no_gel.csv", src.read_bytes())]
    )
    assert status == 200, body
    assert body == out.read_bytes()
    # --set reaches the shipped curve of another configuration, as on the command line
    plane = tmp_path / "plane.csv"
    set_ps = ["--set", "model.kinematics=plane_strain"]
    assert main(["identify", str(src), "--out", str(plane), "-q", *args[:2], *set_ps]) == 0
    status, _, body = post_form(
        server.url + "api/identify",
        [("e_gel_kpa", "7.5"), ("set", "model.kinematics=plane_strain")],
        [("file", "no_gel.csv", src.read_bytes())],
    )
    assert status == 200
    assert body == plane.read_bytes()
    assert body != out.read_bytes()  # another curve, other moduli


@pytest.mark.parametrize(
    ("fields", "data", "status", "words"),
    [
        ([], b"a,b\n1,2\n", 400, "required column(s) d0_um, df_um, e_gel_kpa missing"),
        ([("confidence", "95")], None, 400, "for 95 % give 0.95"),
        ([("bogus", "1")], None, 400, "unknown field 'bogus'"),
        ([("extrapolate", "maybe")], None, 400, "extrapolate is yes or no"),
        ([("e_gel_kpa", "5")], None, 400, "already has a e_gel_kpa column"),
        ([("set", "geometry.cell_shape=cube")], None, 400, "geometry.cell_shape"),
        ([], b"cell_id,d0_um,df_um,e_gel_kpa\n1,x,2,5\n2,,3,5\n", 422, "no row of"),
    ],
)
def test_api_errors_are_one_line_in_words(
    server, measurements, fields, data, status, words
) -> None:
    payload = data if data is not None else measurements.read_bytes()
    got, _headers, body = post_form(
        server.url + "api/identify", fields, [("file", "m.csv", payload)]
    )
    text = body.decode()
    assert got == status, text
    assert words in text
    assert text.count("\n") == 1 and "Traceback" not in text
    assert "confiner-web-" not in text  # the server's temporary folder is not shown


def test_api_needs_a_table_file(server) -> None:
    status, _, body = post_form(server.url + "api/identify", [("e_gel_kpa", "5")])
    assert status == 400 and b"no measurement table" in body
    status, _, body = post_form(server.url + "api/identify", files=[("file", "run.py", b"x=1")])
    assert status == 400 and b"not a file type confiner reads" in body
    status, _, body = request(server.url + "api/identify", "POST", b"d0_um=1")
    assert status == 400 and b"multipart" in body


def _page_identify(server, data: bytes, name: str = "m.csv", fields=()) -> str:
    status, _, body = post_form(server.url + "identify", fields, [("file", name, data)])
    assert status == 200, body
    return body.decode()


def _job(fragment: str) -> str:
    return fragment.split('data-job="')[1].split('"')[0]


@pytest.fixture(scope="module")
def page(server, measurements) -> str:
    """The page's fragment for the example experiment (charts included: ~3 s)."""
    return _page_identify(server, measurements.read_bytes(), "measurements.csv")


def test_page_fragment_table_charts_and_downloads(server, page, cli_results) -> None:
    html = page
    assert "36 rows" in html and 'class="pill ok"' in html and 'class="pill bad"' in html
    assert html.count("<tr>") >= 36 and 'class="bad"' in html  # the invalid row, in red
    for alt in ("abacus", "population", "comparison"):
        assert f'alt="{alt}"' in html
    assert "Comparison of conditions" in html and "Adaptation check" in html
    job = _job(html)
    status, headers, body = request(f"{server.url}download/{job}/csv")
    assert status == 200 and body == cli_results
    assert 'filename="results.csv"' in headers["content-disposition"]
    status, _, body = request(f"{server.url}download/{job}/xlsx")
    pytest.importorskip("openpyxl")
    sheets = pd.read_excel(io.BytesIO(body), sheet_name=None)
    assert set(sheets) == {"results", "provenance"}
    assert len(sheets["results"]) == 36
    status, headers, body = request(f"{server.url}download/{job}/html")
    assert status == 200 and headers["content-type"].startswith("text/html")
    assert b"measurements.csv" in body and b"Adaptation check" in body


def test_sorting_is_by_the_column_clicked(server, page) -> None:
    job = _job(page)
    status, _, body = request(f"{server.url}identify/{job}/table?sort=e_cell_pa&order=desc")
    assert status == 200
    cells = body.decode().split('data-column="e_cell_pa" class="num">')[1:]
    shown = [float(c.split("<")[0]) for c in cells if not c.startswith("<")]
    assert len(shown) == 35  # the invalid row has no modulus and comes last
    assert shown == sorted(shown, reverse=True)
    status, _, body = request(f"{server.url}identify/{job}/table?sort=nope")
    assert status == 400 and b"no column" in body


def test_values_from_a_file_are_escaped(server) -> None:
    data = b"cell_id,d0_um,df_um,e_gel_kpa\n<script>alert(1)</script>,15,21,5\n=1+1,15,20,5\n"
    html = _page_identify(server, data)
    assert "<script>alert" not in html
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in html
    _status, _, body = post_form(server.url + "api/identify", files=[("file", "m.csv", data)])
    assert b"=1+1," in body  # a formula-looking id stays text: nothing evaluates it


def test_an_uploaded_curve_is_used_as_with_curve(server, measurements, tmp_path) -> None:
    from importlib import resources

    curve = tmp_path / "my_curve.tsv"
    name = "plane_strain-bonded-hemisphere-d0.5.tsv"
    curve.write_bytes(resources.files("confiner.data.curves").joinpath(name).read_bytes())
    out = tmp_path / "cli.csv"
    assert (
        main(["identify", str(measurements), "--curve", str(curve), "--out", str(out), "-q"]) == 0
    )
    status, _, body = post_form(
        server.url + "api/identify",
        files=[
            ("file", "m.csv", measurements.read_bytes()),
            ("curve", "my_curve.tsv", curve.read_bytes()),
        ],
    )
    assert status == 200, body
    assert body == out.read_bytes()
    status, _, body = post_form(
        server.url + "api/identify",
        files=[("file", "m.csv", measurements.read_bytes()), ("curve", "c.tsv", b"not a curve")],
    )
    assert status == 400 and b"Traceback" not in body and body.count(b"\n") == 1


def test_an_unexpected_failure_is_said_in_words(server, measurements, monkeypatch) -> None:
    from confiner.web import _app

    def broken(*args, **kwargs):
        raise RuntimeError("disk on fire")

    monkeypatch.setattr(_app, "identify_upload", broken)
    status, _, body = post_form(
        server.url + "identify",
        files=[("file", "m.csv", measurements.read_bytes())],
        headers={"HX-Request": "true"},
    )
    text = body.decode()
    assert status == 500 and "could not finish this (RuntimeError: disk on fire)" in text
    assert 'class="error"' in text and "Traceback" not in text and "File " not in text
