"""The HTML report and the compare/report commands."""

from __future__ import annotations

import json
import stat
import warnings
from html.parser import HTMLParser

import pandas as pd
import pytest

from confiner.cli import main
from confiner.curves import default_curve
from confiner.data import example_experiment
from confiner.identify import identify_frame, provenance_path, read_measurements, read_results
from confiner.identify._batch import file_sha256
from confiner.report import build_report
from confiner.report._build import _section_assumptions, _section_provenance

META_KEYS = ("confiner_version", "git_commit", "confidence", "created_utc")

EVIL = "<script>alert('x')</script>"


class Page(HTMLParser):
    """Text, tags and image sources of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.tags: list[str] = []
        self.images: list[str] = []
        self.urls: list[str] = []
        self.text: list[str] = []

    def handle_starttag(self, tag, attrs):
        self.tags.append(tag)
        attrs = dict(attrs)
        if tag == "img":
            self.images.append(attrs.get("src", ""))
        self.urls += [v for k, v in attrs.items() if k in ("href", "src") and v]

    def handle_data(self, data):
        self.text.append(data)


def _results() -> tuple[pd.DataFrame, dict]:
    frame = read_measurements(example_experiment())
    frame.loc[0, "cell_id"] = EVIL
    frame.loc[1, "df_um"] = "9.0"  # narrower than D0: out of range
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        results = identify_frame(frame)
    provenance = {
        "generator": "confiner test",
        "input_file": "example_experiment.csv",
        "input_sha256": "0" * 64,
        "table_id": "axisymmetric-bonded-hemisphere-d0.5-96275f7f-94236d87",
        **results.attrs["identification"],
    }
    return results, provenance


@pytest.fixture(scope="module")
def page(tmp_path_factory):
    results, provenance = _results()
    out = tmp_path_factory.mktemp("rep") / "report.html"
    path = build_report(results, provenance, out, reference="control")
    return results, path, path.read_text(encoding="utf-8")


def test_page_parses_and_holds_every_cell_and_status(page):
    results, path, raw = page
    parser = Page()
    parser.feed(raw)
    parser.close()
    text = "\n".join(parser.text)
    for cell in results["cell_id"]:
        assert cell in text
    for status in results["status"].unique():
        assert status in text
    assert {"ok", "out_of_range", "invalid_input: df_um missing or not a number"} <= set(
        results["status"]
    )
    for heading in ("Inputs", "Assumptions", "Summary of statuses", "Results", "Charts"):
        assert heading in text
    assert "Comparison of conditions" in text and "Adaptation check" in text
    assert "not used: the table is for a fixed piston travel" in text
    assert stat.S_IMODE(path.stat().st_mode) & 0o044 == 0o044  # group and others read it


def test_charts_are_embedded_and_nothing_is_fetched(page):
    _, _, raw = page
    parser = Page()
    parser.feed(raw)
    assert len(parser.images) >= 3  # abacus, population, comparison
    assert all(src.startswith("data:image/png;base64,") for src in parser.images)
    assert all(u.startswith("data:") for u in parser.urls)
    assert "http://" not in raw and "https://" not in raw
    assert "<link" not in raw and "<script" not in raw.replace("&lt;script", "")


def test_a_script_cell_id_is_escaped(page):
    _, _, raw = page
    parser = Page()
    parser.feed(raw)
    assert "script" not in parser.tags
    assert "&lt;script&gt;alert(&#x27;x&#x27;)&lt;/script&gt;" in raw


def test_report_refuses_its_input_and_other_file_types(tmp_path):
    results, provenance = _results()
    res = tmp_path / "results.html"
    res.write_text("x")
    with pytest.raises(ValueError, match="is the results file itself"):
        build_report(results, provenance, res, results_path=res)
    with pytest.raises(ValueError, match=r"name it \*\.html"):
        build_report(results, provenance, tmp_path / "r.pdf")
    # A curve that is not shipped: no abacus, the assumptions from the recorded configuration.
    config = default_curve().metadata["config"]
    bare = build_report(
        results.drop(columns=["group"]),
        {"table_id": "somebody-elses-curve", "curve_config": config},
        tmp_path / "bare.html",
    )
    raw = bare.read_text(encoding="utf-8")
    assert "No abacus: the master curve of these results is not known" in raw
    assert "From the configuration recorded" in raw and "fixed piston travel of 0.5 D0" in raw
    assert "Comparison of conditions" not in raw
    # Nothing recorded at all: said, not guessed.
    assert "configuration cannot be shown here" in "".join(_section_assumptions(None, {}))
    assert "None found" in "".join(_section_provenance({}, {k: "" for k in META_KEYS}))


def test_read_results_keeps_text_ids_and_reads_the_sidecar(tmp_path):
    path = tmp_path / "r.csv"
    path.write_text("cell_id,e_cell_pa,status,note\n#1,100,ok,\nNA,,invalid_input: x,a # b\n")
    provenance_path(path).write_text(json.dumps({"table_id": "t"}))
    frame, prov = read_results(path)
    assert frame["cell_id"].tolist() == ["#1", "NA"] and frame["note"].tolist() == ["", "a # b"]
    assert prov == {"table_id": "t"}
    (tmp_path / "m.csv").write_text("cell_id,d0_um\n1,2\n")
    with pytest.raises(ValueError, match="not a results table"):
        read_results(tmp_path / "m.csv")


@pytest.fixture(scope="module")
def results_csv(tmp_path_factory):
    folder = tmp_path_factory.mktemp("cli")
    out = folder / "results.csv"
    assert main(["identify", str(example_experiment()), "--out", str(out)]) == 0
    return out


def test_cli_compare_json_and_chart(results_csv, capsys):
    chart = results_csv.with_name("cmp.png")
    code = main(
        ["compare", str(results_csv), "--reference", "control", "--chart", str(chart), "--json"]
    )
    data = json.loads(capsys.readouterr().out)
    assert code == 0 and chart.read_bytes()[:4] == b"\x89PNG"
    assert data["reference"] == "control" and data["excluded"] == {"invalid_input": 1}
    assert [g["group"] for g in data["groups"]] == ["blebbistatin", "control"]
    assert data["contrasts"][0]["ratio_low"] < 0.5 < data["contrasts"][0]["ratio_high"]
    # an existing chart is kept without --force; the input is never a chart
    assert main(["compare", str(results_csv), "--chart", str(chart)]) == 2
    assert "use --force" in capsys.readouterr().err
    assert main(["compare", str(results_csv), "--chart", str(results_csv)]) == 2
    assert main(["compare", str(results_csv), "--by", "condition"]) == 2
    assert "column 'condition' is not in the results" in capsys.readouterr().err
    assert main(["compare", str(results_csv), "--chart", "x.txt"]) == 2


def test_cli_compare_without_any_ok_cell_exits_1(tmp_path, capsys):
    path = tmp_path / "r.csv"
    path.write_text("cell_id,group,e_cell_pa,status\na,g,,out_of_range\n")
    assert main(["compare", str(path)]) == 1
    assert "no cell has status ok" in capsys.readouterr().err


def test_cli_report(results_csv, capsys):
    out = results_csv.with_name("report.html")
    assert main(["report", str(results_csv), "--out", str(out), "--reference", "control"]) == 0
    raw = out.read_text(encoding="utf-8")
    assert file_sha256(results_csv) in raw and file_sha256(example_experiment()) in raw
    assert "Synthetic data." in raw
    before = out.read_bytes()
    assert main(["report", str(results_csv), "--out", str(out)]) == 2
    assert "use --force" in capsys.readouterr().err and out.read_bytes() == before
    assert main(["report", str(results_csv), "--out", str(results_csv), "--force"]) == 2
    assert "never writes over its input" in capsys.readouterr().err
    assert main(["report", str(results_csv.with_name("missing.csv"))]) == 2
    with pytest.raises(SystemExit) as exit_info:
        main(["report", str(results_csv), "--confidence", "95"])
    assert exit_info.value.code == 2
    assert "between 0 and 1, got 95 (for 95 % give 0.95)" in capsys.readouterr().err
