"""Security of the local server, even on loopback: one test per rule."""

from __future__ import annotations

import http.client
import os

import pytest

from confiner.web import MAX_UPLOAD_BYTES
from tests.web._http import multipart, post_form, request

TINY = b"cell_id,d0_um,df_um,e_gel_kpa\n1,15,21,5\n"


def _workspace(server):
    return server.app.app.state.workspace


@pytest.mark.parametrize(
    ("headers", "words"),
    [
        ({"Origin": "http://evil.example"}, b"another origin (http://evil.example)"),
        ({"Origin": "null"}, b"another origin (null)"),
        ({"Sec-Fetch-Site": "cross-site"}, b"Sec-Fetch-Site: cross-site"),
        ({"Sec-Fetch-Site": "same-site"}, b"Sec-Fetch-Site: same-site"),
    ],
)
@pytest.mark.parametrize("path", ["api/identify", "identify", "simulate"])
def test_cross_origin_posts_are_refused(server, headers, words, path) -> None:
    before = set(os.listdir(_workspace(server).root))
    status, _, body = post_form(server.url + path, files=[("file", "m.csv", TINY)], headers=headers)
    assert status == 403 and words in body
    assert set(os.listdir(_workspace(server).root)) == before  # nothing was run


def test_same_origin_posts_and_scripts_are_accepted(server) -> None:
    host = f"127.0.0.1:{server.port}"
    for headers in (
        {},  # curl, a script: no Origin, no Sec-Fetch-Site
        {"Origin": f"http://{host}", "Sec-Fetch-Site": "same-origin"},  # the page itself
    ):
        status, _, _ = post_form(
            server.url + "api/identify", files=[("file", "m.csv", TINY)], headers=headers
        )
        assert status == 200


def test_other_host_names_are_refused(server) -> None:
    # DNS rebinding: a name of another site that resolves to 127.0.0.1
    status, _, body = request(server.url, headers={"Host": f"evil.example:{server.port}"})
    assert status == 403 and b"127.0.0.1" in body
    status, _, _ = request(server.url, headers={"Host": f"localhost:{server.port}"})
    assert status == 200


def test_upload_limit_is_50_mb(server) -> None:
    assert MAX_UPLOAD_BYTES == 50 * 1024 * 1024
    conn = http.client.HTTPConnection("127.0.0.1", server.port, timeout=30)
    try:  # a body announced larger than the limit is refused before it is sent
        conn.putrequest("POST", "/api/identify")
        conn.putheader("Content-Type", "multipart/form-data; boundary=x")
        conn.putheader("Content-Length", str(MAX_UPLOAD_BYTES + 1))
        conn.endheaders()
        resp = conn.getresponse()
        assert resp.status == 413
        assert b"larger than the limit, 50 MiB" in resp.read()
    finally:
        conn.close()


def test_streamed_body_past_the_limit_is_refused() -> None:
    from confiner.web._serve import LocalServer

    srv = LocalServer(max_upload_bytes=4096).start()
    try:
        body, ctype = multipart(files=[("file", "m.csv", TINY * 400)])
        conn = http.client.HTTPConnection("127.0.0.1", srv.port, timeout=30)
        chunks = (body[i : i + 1000] for i in range(0, len(body), 1000))
        try:  # no Content-Length: counted as it arrives
            conn.request(
                "POST", "/api/identify", body=chunks, headers={"Content-Type": ctype},
                encode_chunked=True,
            )  # fmt: skip
            resp = conn.getresponse()
            assert resp.status == 413 and b"larger than" in resp.read()
        finally:
            conn.close()
        small, ctype = multipart(files=[("file", "m.csv", TINY)])
        status, _, _ = request(srv.url + "api/identify", "POST", small, {"Content-Type": ctype})
        assert status == 200
    finally:
        srv.stop()


@pytest.mark.parametrize(
    "path",
    [
        "download/../../etc/passwd",
        "download/%2e%2e/%2e%2e/etc/passwd",
        "download/{job}/..%2F..%2Fetc%2Fpasswd",
        "download/{job}/results.csv",
        "download/{job}/measurements.csv",
        "download/00000000000000000000000000000000/csv",
        "download/..%2F{job}/csv",
        "static/..%2F_app.py",
        "static/htmx-LICENSE.txt",
        "identify/{job}/..%2F..%2Fetc/table",
    ],
)
def test_files_are_served_by_id_only(server, path) -> None:
    _, headers, _ = post_form(server.url + "api/identify", files=[("file", "m.csv", TINY)])
    job = headers["x-confiner-job"]
    assert request(f"{server.url}download/{job}/csv")[0] == 200
    status, _, body = request(server.url + path.format(job=job))
    assert status == 404
    assert b"root:" not in body and b"cell_id" not in body


def test_no_code_runs_from_inputs(server, tmp_path, monkeypatch) -> None:
    marker = tmp_path / "ran"
    payloads = [
        ("set", f"cell.nu=__import__('os').system('touch {marker}')"),
        ("set", f"model.kinematics=$(touch {marker})"),
        ("map", f"__import__('os').system('touch {marker}')=d0_um"),
        ("e_gel_kpa", f"__import__('os').system('touch {marker}')"),
    ]
    for field in payloads:
        status, _, body = post_form(server.url + "api/identify", [field], [("file", "m.csv", TINY)])
        assert status == 400, body
    status, _, body = post_form(
        server.url + "simulate", [("modulus_ratio", f"__import__('os').system('touch {marker}')")]
    )
    assert status == 400 and b"modulus ratio E_cell/E_gel: expected a number" in body
    assert not marker.exists()


def test_uploaded_names_stay_in_the_job_folder(server) -> None:
    ws = _workspace(server)
    status, headers, _ = post_form(
        server.url + "api/identify", files=[("file", "../../../../tmp/evil name.csv", TINY)]
    )
    assert status == 200
    folder = ws.root / headers["x-confiner-job"]
    assert sorted(p.name for p in folder.iterdir()) == [
        "evil_name.csv",
        "results.csv",
        "results.csv.provenance.json",
    ]


def test_temporary_files_are_removed() -> None:
    from confiner.web._serve import LocalServer
    from confiner.web._workspace import Workspace

    srv = LocalServer().start()
    ws = _workspace(srv)
    status, headers, _ = post_form(srv.url + "api/identify", files=[("file", "m.csv", TINY)])
    assert status == 200 and (ws.root / headers["x-confiner-job"]).is_dir()
    # a refused upload leaves no folder behind
    post_form(srv.url + "api/identify", files=[("file", "m.csv", b"a,b\n1,2\n")])
    assert os.listdir(ws.root) == [headers["x-confiner-job"]]
    srv.stop()
    assert not ws.root.exists()  # the whole folder goes with the server

    small = Workspace(max_jobs=2)
    ids = []
    for _ in range(3):
        job_id, _folder = small.new_folder()
        small.add(job_id, object())
        ids.append(job_id)
    assert sorted(os.listdir(small.root)) == sorted(ids[1:])  # the oldest was removed
    assert small.get(ids[0]) is None and small.get("../x") is None
    small.close()
    assert not small.root.exists()


def test_the_page_loads_nothing_from_elsewhere(server) -> None:
    status, headers, body = request(server.url)
    page = body.decode()
    assert status == 200
    assert "default-src 'none'" in headers["content-security-policy"]
    assert "http://" not in page and "https://" not in page and "//cdn" not in page
    for asset in ("static/htmx.min.js", "static/confiner.js", "static/confiner.css"):
        assert f'"/{asset}"' in page
        assert request(server.url + asset)[0] == 200
