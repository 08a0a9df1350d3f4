"""A local web page for confiner: identify a table, run a simulation (``confiner serve``).

Needs the optional extra ``confiner[web]`` (Starlette, uvicorn, python-multipart).
The server listens on 127.0.0.1 only; the page loads no asset from the internet.
"""

from confiner.web._app import create_app
from confiner.web._security import MAX_UPLOAD_BYTES
from confiner.web._serve import serve

__all__ = ["MAX_UPLOAD_BYTES", "create_app", "serve"]
