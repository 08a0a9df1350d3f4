"""A tiny HTTP client for the web tests (standard library only): multipart posts."""

from __future__ import annotations

import http.client
import secrets
import urllib.parse
from collections.abc import Iterable


def multipart(
    fields: Iterable[tuple[str, str]] = (), files: Iterable[tuple[str, str, bytes]] = ()
) -> tuple[bytes, str]:
    """The body and content type of a multipart form: text fields and (field, name, data)."""
    boundary = "confiner" + secrets.token_hex(8)
    parts: list[bytes] = []
    for name, value in fields:
        parts.append(
            f'--{boundary}\r\nContent-Disposition: form-data; name="{name}"\r\n\r\n'.encode()
            + value.encode()
            + b"\r\n"
        )
    for name, filename, data in files:
        parts.append(
            f'--{boundary}\r\nContent-Disposition: form-data; name="{name}"; '
            f'filename="{filename}"\r\nContent-Type: application/octet-stream\r\n\r\n'.encode()
            + data
            + b"\r\n"
        )
    parts.append(f"--{boundary}--\r\n".encode())
    return b"".join(parts), f"multipart/form-data; boundary={boundary}"


def request(
    url: str,
    method: str = "GET",
    body: bytes | None = None,
    headers: dict[str, str] | None = None,
) -> tuple[int, dict[str, str], bytes]:
    """Status, headers (lower-case names) and body of one request."""
    parsed = urllib.parse.urlsplit(url)
    conn = http.client.HTTPConnection(parsed.hostname, parsed.port, timeout=120)
    try:
        path = parsed.path + (f"?{parsed.query}" if parsed.query else "")
        conn.request(method, path, body=body, headers=headers or {})
        resp = conn.getresponse()
        return resp.status, {k.lower(): v for k, v in resp.getheaders()}, resp.read()
    finally:
        conn.close()


def post_form(
    url: str,
    fields: Iterable[tuple[str, str]] = (),
    files: Iterable[tuple[str, str, bytes]] = (),
    headers: dict[str, str] | None = None,
) -> tuple[int, dict[str, str], bytes]:
    """POST a multipart form."""
    body, ctype = multipart(fields, files)
    return request(url, "POST", body, {"Content-Type": ctype, **(headers or {})})
