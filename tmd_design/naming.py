"""Problem names that are safe as folder and file names."""

from __future__ import annotations

import re

MAX_NAME_CHARS = 100
_UNSAFE = re.compile(r"[^A-Za-z0-9_.\-]+")


def safe_name(name: str, fallback: str = "problem") -> str:
    """A folder name that cannot leave its parent: no separators, no leading dots, bounded length.

    ``..``, ``.``, ``a/b`` and 300-character names all map to something harmless and readable
    (``a_b``, a truncated name with its length kept under ``MAX_NAME_CHARS``).
    """
    text = _UNSAFE.sub("_", str(name)).strip("._-")
    text = re.sub(r"\.{2,}", ".", text)[:MAX_NAME_CHARS].rstrip("._-")
    return text or fallback
