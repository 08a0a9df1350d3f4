"""Output files: atomic writes, readable modes and the overwrite rule.

Every file confiner writes for a user goes through here, so the same promises hold
for every command:

- a file is written to a temporary name in the same folder and renamed into place,
  so an interrupted or failed run never leaves a truncated file;
- the new file gets the ordinary mode of the user's umask (0644 under the usual
  022), so a shared lab folder can read it (``mkstemp`` alone would give 0600);
- an existing file is replaced only when the caller says so (``--force``), and an
  input of the same run is never replaced, even then.
"""

from __future__ import annotations

import os
import tempfile
from collections.abc import Iterable
from pathlib import Path

from confiner._errors import OutputFileError


def _umask() -> int:
    mask = os.umask(0)
    os.umask(mask)
    return mask


def _same_file(a: Path, b: Path) -> bool:
    try:
        return a.exists() and b.exists() and os.path.samefile(a, b)
    except OSError:
        return a.resolve() == b.resolve()


def check_output(
    path: str | os.PathLike[str],
    *,
    inputs: Iterable[str | os.PathLike[str]] = (),
    force: bool = False,
    suffixes: Iterable[str] | None = None,
    what: str = "output",
) -> Path:
    """Validate an output path before any work is done.

    Parameters
    ----------
    path : path
        The file to be written.
    inputs : iterable of paths
        The run's input files: the output may never be one of them.
    force : bool
        Allow replacing an existing file (never an input).
    suffixes : iterable of str, optional
        Allowed file name endings (lower case, with the dot), e.g. ``(".csv", ".tsv")``.
    what : str
        What the file is, for the messages (e.g. ``"results table"``).

    Returns
    -------
    pathlib.Path

    Raises
    ------
    OutputFileError
        The path is an input, exists without ``force``, is a folder, has a suffix
        that is not allowed, or its folder cannot be written.
    """
    out = Path(path)
    for source in inputs:
        if _same_file(out, Path(source)) or out.resolve() == Path(source).resolve():
            raise OutputFileError(
                f"{out} is also the input: confiner never writes over its input; "
                "choose another output name"
            )
    if out.is_dir():
        raise OutputFileError(f"{out} is a folder; give a file name for the {what}")
    if suffixes is not None:
        allowed = tuple(s.lower() for s in suffixes)
        if out.suffix.lower() not in allowed:
            raise OutputFileError(
                f"{out}: a {what} must end in {', '.join(allowed)} (the file type follows "
                "the name); choose one of those"
            )
    if out.exists() and not force:
        raise OutputFileError(
            f"{out} exists; use --force to replace it, or choose another output name"
        )
    folder = out.parent if str(out.parent) else Path(".")
    if folder.exists() and not folder.is_dir():
        raise OutputFileError(f"{folder} is not a folder; cannot write {out}")
    if folder.exists() and not os.access(folder, os.W_OK | os.X_OK):
        raise OutputFileError(f"cannot write into {folder} (no permission); choose another folder")
    if out.exists() and not os.access(out, os.W_OK):
        raise OutputFileError(f"{out} is read-only; choose another output name")
    return out


def write_atomic(path: str | os.PathLike[str], data: str | bytes) -> Path:
    """Write text or bytes to ``path`` through a temporary file and a rename.

    The file gets mode ``0666 & ~umask``; the folder is created if needed. On any
    error (or Ctrl-C) the temporary file is removed and an existing file at
    ``path`` is left as it was.

    Parameters
    ----------
    path : path
        Destination.
    data : str or bytes
        Content (text is written as UTF-8 with the newlines given).

    Returns
    -------
    pathlib.Path
    """
    path = Path(path)
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", dir=path.parent)
    except OSError as exc:
        raise OutputFileError(f"cannot write {path}: {exc.strerror or exc}") from None
    try:
        if isinstance(data, bytes):
            with os.fdopen(fd, "wb") as fh:
                fh.write(data)
        else:
            with os.fdopen(fd, "w", encoding="utf-8", newline="") as fh:
                fh.write(data)
        os.chmod(tmp, 0o666 & ~_umask())
        os.replace(tmp, path)
    except BaseException as exc:
        Path(tmp).unlink(missing_ok=True)
        if isinstance(exc, OSError):
            raise OutputFileError(f"cannot write {path}: {exc.strerror or exc}") from None
        raise
    return path
