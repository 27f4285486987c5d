# pygraphviz with its bundled fontconfig initialised without warnings on stderr.
"""pygraphviz, imported with its bundled fontconfig initialised quietly.

pygraphviz's wheels bundle Graphviz with its own (older) fontconfig.  The first
text layout in a process initialises fontconfig, which parses every template in
the system's ``/usr/share/fontconfig/conf.avail``, whatever ``FONTCONFIG_FILE``
says, and warns on stderr about elements newer than itself
(``unknown element "reset-dirs"``).  :func:`quiet_pygraphviz` does that first
layout once, with the process's stderr (file descriptor 2) captured, and passes
every captured line except fontconfig's on; later layouts do not parse the
configuration again.

Example:
    >>> pygraphviz = quiet_pygraphviz()
    >>> pygraphviz.AGraph(string="digraph { a -> b }").draw(format="svg", prog="dot")[:5]
    b'<?xml'
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile

__all__ = ["fontconfig_lines_dropped", "quiet_pygraphviz"]

_INITIALISED = False


@contextlib.contextmanager
def fontconfig_lines_dropped():
    """Captures file descriptor 2 for the block and writes back all but fontconfig's lines."""
    try:
        sys.stderr.flush()
        saved = os.dup(2)
    except (OSError, ValueError, AttributeError):  # no usable stderr: nothing to keep clean
        yield
        return
    with tempfile.TemporaryFile() as captured:
        os.dup2(captured.fileno(), 2)
        try:
            yield
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            captured.seek(0)
            kept = [line for line in captured.read().decode(errors="replace").splitlines(True)
                    if not line.startswith("Fontconfig ")]
            if kept:
                sys.stderr.write("".join(kept))


def quiet_pygraphviz():
    """The ``pygraphviz`` module, its fontconfig initialised by one captured text layout."""
    global _INITIALISED
    import pygraphviz

    if not _INITIALISED:
        with fontconfig_lines_dropped():
            pygraphviz.AGraph(string='digraph { a [label="Aa"] }').layout(prog="dot")
        _INITIALISED = True
    return pygraphviz
