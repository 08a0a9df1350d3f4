"""The server's guard: loopback host names only, no cross-origin writes, a body-size limit.

Applied to every request before any route runs (an ASGI middleware):

- the ``Host`` header must name the loopback interface (``127.0.0.1``,
  ``localhost`` or ``[::1]``), so a page on another site cannot reach the server
  through a DNS name that resolves to 127.0.0.1 (DNS rebinding);
- a request that changes state (any method but GET/HEAD) is refused when the
  browser says it comes from another site (``Sec-Fetch-Site`` other than
  ``same-origin``/``none``) or its ``Origin`` is not this server; scripts such as
  curl send neither header and are let through;
- a request body larger than :data:`MAX_UPLOAD_BYTES` is refused with 413, from
  its ``Content-Length`` or, without one, as soon as that many bytes arrived
  (the body is read here, at most the limit, before the application sees it).
"""

from __future__ import annotations

from collections.abc import Awaitable, Callable, MutableMapping
from typing import Any

MAX_UPLOAD_BYTES = 50 * 1024 * 1024
"""Largest request body (an uploaded table with its form): 50 MiB (52.4 MB)."""

LOOPBACK_HOSTS = ("127.0.0.1", "localhost", "[::1]")
"""Host names the server answers to."""

SAFE_METHODS = ("GET", "HEAD")

Scope = MutableMapping[str, Any]
Message = MutableMapping[str, Any]
Receive = Callable[[], Awaitable[Message]]
Send = Callable[[Message], Awaitable[None]]
ASGIApp = Callable[[Scope, Receive, Send], Awaitable[None]]


def host_name(host: str) -> str:
    """The name part of a ``Host`` header (``127.0.0.1:8765`` -> ``127.0.0.1``)."""
    host = host.strip().lower()
    if host.startswith("["):
        return host[: host.find("]") + 1] if "]" in host else host
    return host.rsplit(":", 1)[0] if ":" in host else host


def cross_origin_refusal(headers: dict[str, str]) -> str | None:
    """Why a state-changing request is refused as cross-origin, or None to accept it.

    Parameters
    ----------
    headers : dict
        Request headers, names in lower case.

    Examples
    --------
    >>> cross_origin_refusal({"host": "127.0.0.1:8765"}) is None  # curl, a script
    True
    >>> cross_origin_refusal({"host": "127.0.0.1:8765", "origin": "http://127.0.0.1:8765"})
    >>> cross_origin_refusal({"host": "127.0.0.1:8765", "sec-fetch-site": "cross-site"})
    'refused: a request from another web site (Sec-Fetch-Site: cross-site)'
    """
    site = headers.get("sec-fetch-site")
    if site is not None and site not in ("same-origin", "none"):
        return f"refused: a request from another web site (Sec-Fetch-Site: {site})"
    origin = headers.get("origin")
    if origin is not None and origin != f"http://{headers.get('host', '')}":
        return f"refused: a request from another origin ({origin})"
    return None


class Guard:
    """ASGI middleware applying the rules of this module.

    Parameters
    ----------
    app : ASGI application
        The application behind the guard.
    max_body_bytes : int
        Request-body limit in bytes (default :data:`MAX_UPLOAD_BYTES`).
    """

    def __init__(self, app: ASGIApp, max_body_bytes: int = MAX_UPLOAD_BYTES) -> None:
        self.app = app
        self.max_body_bytes = max_body_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        headers = {k.decode("latin-1").lower(): v.decode("latin-1") for k, v in scope["headers"]}
        if host_name(headers.get("host", "")) not in LOOPBACK_HOSTS:
            await _plain(send, 403, "refused: this server answers on 127.0.0.1 (localhost) only")
            return
        if scope["method"] in SAFE_METHODS:
            await self.app(scope, receive, send)
            return
        refusal = cross_origin_refusal(headers)
        if refusal is not None:
            await _plain(send, 403, refusal)
            return
        limit = self.max_body_bytes
        too_large = (
            f"the upload is larger than the limit, {limit / 2**20:g} MiB: split the table, or "
            "save it as CSV (smaller than Excel)"
        )
        length = headers.get("content-length", "")
        if length.isdigit() and int(length) > limit:
            await _plain(send, 413, too_large)
            return
        # The body is read here, up to the limit, then handed to the application.
        chunks: list[bytes] = []
        received = 0
        while True:
            message = await receive()
            if message["type"] != "http.request":
                return  # the client went away
            chunk = message.get("body", b"")
            received += len(chunk)
            if received > limit:
                await _plain(send, 413, too_large)
                return
            chunks.append(chunk)
            if not message.get("more_body", False):
                break
        body = b"".join(chunks)
        delivered = False

        async def replay() -> Message:
            nonlocal delivered
            if delivered:
                return await receive()
            delivered = True
            return {"type": "http.request", "body": body, "more_body": False}

        await self.app(scope, replay, send)


async def _plain(send: Send, status: int, text: str) -> None:
    body = text.encode("utf-8")
    await send(
        {
            "type": "http.response.start",
            "status": status,
            "headers": [
                (b"content-type", b"text/plain; charset=utf-8"),
                (b"content-length", str(len(body)).encode()),
            ],
        }
    )
    await send({"type": "http.response.body", "body": body})
