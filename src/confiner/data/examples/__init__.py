"""The shipped synthetic example experiment (see README.md here)."""
