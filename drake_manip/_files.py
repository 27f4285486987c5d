"""Files written whole or not at all.

Every file the library writes (logs, pictures, summaries, tables) goes through
:func:`atomic_path`: the content is written to a temporary file beside the target, then
renamed over it, so an interrupted run never leaves a half-written file.

Example::

    with atomic_path("out/summary.json") as tmp:
        tmp.write_text(text)
"""

from __future__ import annotations

import contextlib
import os
import tempfile
from pathlib import Path

__all__ = ["atomic_path", "atomic_write_bytes", "atomic_write_text"]


@contextlib.contextmanager
def atomic_path(path):
    """Yields a temporary path beside ``path``; renames it to ``path`` if the block succeeds.

    The temporary file keeps ``path``'s suffix, so writers that choose a format by suffix
    (matplotlib, Graphviz) still work. On an exception it is removed and ``path`` is untouched.

    Args:
        path: The file to write (its folder must exist).
    """
    target = Path(path)
    fd, name = tempfile.mkstemp(prefix=f".{target.stem}.", suffix=target.suffix, dir=target.parent)
    os.close(fd)
    tmp = Path(name)
    try:
        yield tmp
        os.replace(tmp, target)
    except BaseException:
        tmp.unlink(missing_ok=True)
        raise


def atomic_write_text(path, text: str) -> Path:
    """Writes ``text`` to ``path`` atomically (UTF-8) and returns the path.

    Args:
        path: The file to write.
        text: Its content.
    """
    with atomic_path(path) as tmp:
        tmp.write_text(text, encoding="utf-8")
    return Path(path)


def atomic_write_bytes(path, data: bytes) -> Path:
    """Writes ``data`` to ``path`` atomically and returns the path.

    Args:
        path: The file to write.
        data: Its content.
    """
    with atomic_path(path) as tmp:
        tmp.write_bytes(data)
    return Path(path)
