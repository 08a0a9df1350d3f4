"""Collection rules for the whole repository (tests/ and the doctests of src/)."""

import importlib.util

# confiner.web needs the optional extra confiner[web]; without it its doctests are not
# collected (tests/web skips itself with the reason).
_WEB = ("starlette", "uvicorn", "python_multipart")
collect_ignore_glob = (
    [] if all(importlib.util.find_spec(m) for m in _WEB) else ["src/confiner/web/*.py"]
)
