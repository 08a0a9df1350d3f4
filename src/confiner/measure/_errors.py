"""The error raised for an image that cannot be measured."""

from __future__ import annotations

from confiner._errors import ConfinerError


class ImageError(ConfinerError, ValueError):
    """An image, stack or set of frames cannot be measured as given.

    The message names the file, the value found, what is allowed and the fix
    (e.g. an unknown pixel size, frames of different sizes, a one-frame stack).
    """
