"""Running the server: uvicorn on a socket bound to 127.0.0.1 (a free port by default)."""

from __future__ import annotations

import errno
import socket
import threading
import time
import webbrowser
from collections.abc import Callable

from confiner._errors import UsageError
from confiner.web._security import MAX_UPLOAD_BYTES

HOST = "127.0.0.1"


def bind(port: int | None) -> socket.socket:
    """A listening socket on 127.0.0.1: ``port``, or a free one for None or 0.

    Raises
    ------
    UsageError
        The port is taken or not allowed.
    """
    if port is not None and not 0 <= port <= 65535:
        raise UsageError(f"--port must be between 1 and 65535, got {port}")
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    try:
        sock.bind((HOST, port or 0))
    except OSError as exc:
        sock.close()
        if exc.errno == errno.EADDRINUSE:
            raise UsageError(
                f"port {port} is in use (another `confiner serve`?); choose another with "
                "--port, or leave --port out for a free one"
            ) from None
        raise UsageError(f"cannot listen on {HOST}:{port}: {exc.strerror or exc}") from None
    sock.listen(64)
    return sock


class LocalServer:
    """The application served by uvicorn on 127.0.0.1.

    Parameters
    ----------
    port : int, optional
        The port; default: a free one (see :attr:`url`).
    max_upload_bytes : int
        Request-body limit, bytes (default 50 MiB).

    Attributes
    ----------
    app : Guard
        The application (``app.app.state.workspace`` holds the temporary files).
    """

    def __init__(self, port: int | None = None, max_upload_bytes: int = MAX_UPLOAD_BYTES) -> None:
        import uvicorn

        from confiner.web._app import create_app

        self.socket = bind(port)
        self.port = int(self.socket.getsockname()[1])
        self.url = f"http://{HOST}:{self.port}/"
        self.app = create_app(max_upload_bytes)
        config = uvicorn.Config(self.app, log_level="warning", lifespan="on", access_log=False)
        self._server = uvicorn.Server(config)
        self._thread: threading.Thread | None = None

    def run(self) -> None:
        """Serve until stopped (Ctrl-C in the foreground, or :meth:`stop`)."""
        try:
            self._server.run(sockets=[self.socket])
        finally:
            self.socket.close()

    def start(self, timeout_s: float = 30.0) -> LocalServer:
        """Serve from a background thread; returns once the server answers."""
        self._thread = threading.Thread(target=self.run, name="confiner-serve", daemon=True)
        self._thread.start()
        deadline = time.monotonic() + timeout_s
        while not self._server.started:
            if time.monotonic() > deadline or not self._thread.is_alive():
                raise RuntimeError("the server did not start")
            time.sleep(0.02)
        return self

    def stop(self, timeout_s: float = 30.0) -> None:
        """Stop a server started by :meth:`start` (its temporary files are removed)."""
        self._server.should_exit = True
        if self._thread is not None:
            self._thread.join(timeout_s)


def serve(
    port: int | None = None,
    *,
    open_browser: bool = True,
    announce: Callable[[str], None] = print,
) -> None:
    """Serve the page on 127.0.0.1 until Ctrl-C.

    Parameters
    ----------
    port : int, optional
        The port (default: a free one).
    open_browser : bool
        Open the page in the default browser once the server answers.
    announce : callable
        Receives the line that gives the address.
    """
    server = LocalServer(port)
    announce(f"confiner serves {server.url} (127.0.0.1 only); stop with Ctrl-C")
    if open_browser:

        def _open() -> None:
            deadline = time.monotonic() + 30.0
            while not server._server.started and time.monotonic() < deadline:
                time.sleep(0.05)
            webbrowser.open(server.url)

        threading.Thread(target=_open, daemon=True).start()
    server.run()
