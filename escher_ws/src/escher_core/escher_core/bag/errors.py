"""The one error type of bag I/O: its message names the file and what is wrong with it."""
from __future__ import annotations


class BagError(Exception):
    """A bag could not be written or read; str(err) says which file and why."""
