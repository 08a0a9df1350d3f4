"""The web application: the page, its fragments and the HTTP API (Starlette).

Routes
------
``GET /``                                the page
``GET /static/{name}``                   its three assets (a fixed list)
``GET /api/health``                      ``{"status": "ok", "version": ...}``
``POST /api/identify``                   a table in (multipart ``file``), results CSV out
``POST /identify``                       the same, the page's fragment out
``GET /identify/{id}/table``             the results table sorted (``sort``, ``order``)
``GET /download/{id}/{csv|xlsx|html}``   results or report of a job, by id
``POST /simulate``                       start a solve
``GET /simulate/{id}``                   its progress, then its result
``POST /simulate/{id}/cancel``           stop it
"""

from __future__ import annotations

import logging
import warnings
from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from importlib import resources
from pathlib import Path
from typing import Any

from starlette.applications import Starlette
from starlette.concurrency import run_in_threadpool
from starlette.datastructures import UploadFile
from starlette.requests import Request
from starlette.responses import (
    FileResponse,
    HTMLResponse,
    JSONResponse,
    PlainTextResponse,
    Response,
)
from starlette.routing import Route

from confiner._errors import ConfigError, MeasurementTableError, OutputFileError, UsageError
from confiner._version import __version__
from confiner.web import _pages
from confiner.web._identify import TABLE_SUFFIXES, Identification, NoResultError, identify_upload
from confiner.web._identify import results_file as job_file
from confiner.web._security import MAX_UPLOAD_BYTES, Guard
from confiner.web._simulate import Simulations
from confiner.web._workspace import Workspace, safe_name

LOG = logging.getLogger("confiner.web")

STATIC = {
    "htmx.min.js": "text/javascript",
    "confiner.js": "text/javascript",
    "confiner.css": "text/css",
}
"""The only files served from the package (by name from this list, never a path)."""

DOWNLOADS = {
    "csv": ("results.csv", "text/csv"),
    "xlsx": ("results.xlsx", "application/vnd.openxmlformats-officedocument.spreadsheetml.sheet"),
    "html": ("report.html", "text/html"),
}

CSP = (
    "default-src 'none'; script-src 'self'; style-src 'self' 'unsafe-inline'; "
    "img-src 'self' data:; connect-src 'self'; form-action 'self'; base-uri 'none'; "
    "frame-ancestors 'none'"
)
"""The page's content security policy: its own scripts only, no inline script, no
other site (htmx adds inline styles, hence ``'unsafe-inline'`` for styles only)."""

USER_ERRORS = (UsageError, MeasurementTableError, ConfigError, OutputFileError, LookupError)
"""What a user's input can cause: said in words with status 400 (the CLI's exit code 2)."""


class _RefusedError(Exception):
    def __init__(self, message: str, status: int = 400) -> None:
        super().__init__(message)
        self.status = status


def _message(exc: BaseException, replace: dict[str, str]) -> str:
    text = exc.args[0] if isinstance(exc, KeyError) and exc.args else str(exc)
    for old, new in replace.items():
        text = str(text).replace(old, new)
    return str(text)


def _static(request: Request) -> Response:
    name = request.path_params["name"]
    if name not in STATIC:
        return PlainTextResponse("not found", status_code=404)
    data = resources.files("confiner.web").joinpath("static", name).read_bytes()
    if name == "confiner.css":
        from confiner.report._html import CSS

        data = CSS.encode("utf-8") + data
    return Response(data, media_type=STATIC[name], headers={"Cache-Control": "no-cache"})


def _health(request: Request) -> Response:
    return JSONResponse({"status": "ok", "version": __version__})


def _index(request: Request) -> Response:
    return HTMLResponse(_pages.index(__version__), headers={"Content-Security-Policy": CSP})


async def _save_upload(upload: Any, folder: Path, default: str, suffixes: tuple[str, ...]) -> Path:
    if not isinstance(upload, UploadFile):
        raise _RefusedError(f"the {default.split('.')[0]} field must be a file upload")
    name = safe_name(upload.filename, default)
    if Path(name).suffix.lower() not in suffixes:
        raise _RefusedError(
            f"{name}: not a file type confiner reads; give one of {', '.join(suffixes)}"
        )
    path = folder / name
    path.write_bytes(await upload.read())
    return path


async def _identify(request: Request) -> Identification:
    """Run an identification from a multipart form (the page's and the API's path)."""
    app = request.app
    workspace: Workspace = app.state.workspace
    if not request.headers.get("content-type", "").startswith("multipart/form-data"):
        raise _RefusedError("send a multipart form (curl -F file=@measurements.csv ...)")
    async with request.form(max_files=2, max_fields=200) as form:
        upload = form.get("file")
        if upload is None or (isinstance(upload, UploadFile) and not upload.filename):
            raise _RefusedError("no measurement table: choose a file (form field 'file')")
        job_id, folder = workspace.new_folder()
        try:
            table = await _save_upload(upload, folder, "measurements.csv", TABLE_SUFFIXES)
            curve_upload = form.get("curve")
            curve_file = None
            if isinstance(curve_upload, UploadFile) and curve_upload.filename:
                curve_file = await _save_upload(curve_upload, folder, "curve.tsv", (".tsv",))
            fields = [(k, v) for k, v in form.multi_items() if k not in ("file", "curve")]
            bad = [k for k, v in fields if not isinstance(v, str)]
            if bad:
                raise _RefusedError(f"field {bad[0]!r} must be text, not a file")
            texts = [(k, str(v)) for k, v in fields]
            replace = {str(folder) + "/": "", str(folder): ""}
            try:
                job = await run_in_threadpool(
                    identify_upload, job_id, folder, table, texts, curve_file
                )
            except NoResultError as exc:
                raise _RefusedError(_message(exc, replace), 422) from None
            except USER_ERRORS as exc:
                raise _RefusedError(_message(exc, replace)) from None
            except (OSError, UnicodeError) as exc:
                raise _RefusedError(
                    f"{table.name}: cannot be read ({_message(exc, replace)})"
                ) from None
        except BaseException:
            workspace.discard(job_id)
            raise
    workspace.add(job_id, job)
    return job


def _locked(app: Any, fn: Any, *args: Any) -> Any:
    with app.state.simulations.plot_lock:
        return fn(*args)


async def _api_identify(request: Request) -> Response:
    try:
        job = await _identify(request)
    except _RefusedError as exc:
        return PlainTextResponse(f"{exc}\n", status_code=exc.status)
    return FileResponse(
        job.files["csv"],
        media_type="text/csv",
        filename="results.csv",
        headers={"X-Confiner-Job": job.job_id},
    )


def _analysis(job: Identification) -> list[str]:
    from confiner.report._build import analysis_sections

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # small groups; the sections say what they left out
        return analysis_sections(job.frame, job.curve)


async def _page_identify(request: Request) -> Response:
    try:
        job = await _identify(request)
    except _RefusedError as exc:
        return HTMLResponse(_pages.error(str(exc)), status_code=exc.status)
    sections = await run_in_threadpool(_locked, request.app, _analysis, job)
    return HTMLResponse(_pages.identify_result(job, sections))


def _job(request: Request) -> Any:
    return request.app.state.workspace.get(request.path_params["job_id"])


def _table(request: Request) -> Response:
    job = _job(request)
    if not isinstance(job, Identification):
        return HTMLResponse(_pages.error("these results are gone; identify again"), 404)
    sort = request.query_params.get("sort")
    if sort is not None and sort not in job.frame.columns:
        return HTMLResponse(_pages.error(f"no column {sort!r} to sort by"), 400)
    order = request.query_params.get("order", "asc")
    return HTMLResponse(_pages.results_table(job.job_id, job.frame, sort, order == "desc"))


async def _download(request: Request) -> Response:
    job = _job(request)
    kind = request.path_params["kind"]
    if not isinstance(job, Identification) or kind not in DOWNLOADS:
        return PlainTextResponse("not found: files are named by their job id", status_code=404)
    name, media = DOWNLOADS[kind]
    try:
        path = await run_in_threadpool(_locked, request.app, job_file, job, kind)
    except (ImportError, OSError, ValueError) as exc:
        return PlainTextResponse(f"cannot write {name}: {exc}", status_code=500)
    return FileResponse(path, media_type=media, filename=name)


async def _simulate_start(request: Request) -> Response:
    app = request.app
    async with request.form(max_files=0, max_fields=50) as form:
        fields = {k: str(v) for k, v in form.items()}
    job_id, folder = app.state.workspace.new_folder()
    try:
        run = app.state.simulations.start(job_id, folder, fields)
    except (UsageError, ConfigError) as exc:
        app.state.workspace.discard(job_id)
        return HTMLResponse(_pages.error(str(exc)), status_code=400)
    app.state.workspace.add(job_id, run)
    return HTMLResponse(_pages.simulation(run))


def _simulate_poll(request: Request) -> Response:
    run = _job(request)
    if run is None or isinstance(run, Identification):
        return HTMLResponse(_pages.error("no such simulation; start one"), 404)
    return HTMLResponse(_pages.simulation(run))


def _simulate_cancel(request: Request) -> Response:
    run = _job(request)
    if run is None or isinstance(run, Identification):
        return HTMLResponse(_pages.error("no such simulation"), 404)
    run.cancel()
    return HTMLResponse(_pages.simulation(run))


async def _unexpected(request: Request, exc: Exception) -> Response:
    LOG.error("%s %s failed", request.method, request.url.path, exc_info=exc)
    text = (
        f"confiner could not finish this ({type(exc).__name__}: {exc}); the terminal that "
        "runs `confiner serve` shows the details"
    )
    if request.headers.get("hx-request"):
        return HTMLResponse(_pages.error(text), status_code=500)
    return PlainTextResponse(text + "\n", status_code=500)


def create_app(max_upload_bytes: int = MAX_UPLOAD_BYTES) -> Guard:
    """The application behind its guard (an ASGI app for uvicorn or a test client).

    Parameters
    ----------
    max_upload_bytes : int
        Largest request body, bytes (default 50 MiB).

    Returns
    -------
    Guard
        The ASGI application; ``.app`` is the Starlette application, whose
        ``state.workspace`` holds the temporary files (removed at shutdown).
    """

    @asynccontextmanager
    async def lifespan(app: Starlette) -> AsyncIterator[None]:
        try:
            yield
        finally:
            app.state.simulations.stop()
            app.state.workspace.close()

    routes = [
        Route("/", _index),
        Route("/static/{name}", _static),
        Route("/api/health", _health),
        Route("/api/identify", _api_identify, methods=["POST"]),
        Route("/identify", _page_identify, methods=["POST"]),
        Route("/identify/{job_id}/table", _table),
        Route("/download/{job_id}/{kind}", _download),
        Route("/simulate", _simulate_start, methods=["POST"]),
        Route("/simulate/{job_id}", _simulate_poll),
        Route("/simulate/{job_id}/cancel", _simulate_cancel, methods=["POST"]),
    ]
    app = Starlette(routes=routes, lifespan=lifespan, exception_handlers={Exception: _unexpected})
    app.state.workspace = Workspace()
    app.state.simulations = Simulations()
    return Guard(app, max_body_bytes=max_upload_bytes)
