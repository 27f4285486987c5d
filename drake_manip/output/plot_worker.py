# A figure's response plot drawn to PNG, here or in a forked process that imported matplotlib early.
"""A figure's response plot as a PNG, and a process that draws it while the figure simulates.

:func:`draw_png` draws a figure run's ``plot(fig)`` on a bare matplotlib Figure and
writes the PNG.  Importing matplotlib and drawing take about as long as a short
figure's whole simulation, so ``drake-manip run`` first starts a :class:`PlotWorker`:
a forked process that imports matplotlib while the command imports Drake and
simulates.  The command then sends the run's ``plot`` (pickled with cloudpickle, its
closed-over signals included), writes its other files while the worker draws, and
waits for the PNG.  The worker calls the same :func:`draw_png`, so the picture is the
one the command would have drawn itself; where the worker cannot help (no ``fork``,
matplotlib already imported, a plot that cannot be pickled, a failed or hung draw) the
command draws in its own process.

Example::

    worker = PlotWorker.start()              # first, before importing Drake
    ...                                      # build and simulate
    if worker is None or not worker.submit(run.plot, "out/response.png", title="Fig 7.9"):
        draw_png(run.plot, "out/response.png", title="Fig 7.9")
    ...                                      # other files
    if worker is not None and worker.wait() is not None:   # the worker's draw failed
        draw_png(run.plot, "out/response.png", title="Fig 7.9")
    if worker is not None:
        worker.close()
"""

from __future__ import annotations

import os
import pickle
import select
import signal
import struct
import sys
import threading
import time
from pathlib import Path

__all__ = ["DPI", "FIGSIZE", "PlotWorker", "WAIT_SECONDS", "draw_png"]

FIGSIZE = (8.0, 5.0)
"""Size of a response plot [in]."""
DPI = 110
"""Resolution of a response plot [dots per inch]: 880 x 550 pixels."""

WAIT_SECONDS = 60.0
"""How long :meth:`PlotWorker.wait` waits for a drawing before it stops the worker [s]."""

_LENGTH = struct.Struct("!Q")  # each message: its length, then its bytes

_RC = {"axes.titley": 1.0}
"""Axes titles at the axes' top edge.  matplotlib's automatic title position (None) lifts a
title over ticks on top of the axes, which no figure has; skipping it saves a tenth of a draw."""


def draw_png(plot, path, *, title: str, figsize=FIGSIZE, dpi: int = DPI) -> Path:
    """Draws ``plot(fig)`` under ``title`` and writes it to ``path`` as a PNG (atomically).

    A bare matplotlib Figure on its own Agg canvas, made at the PNG's resolution and written
    with the canvas's ``print_png``: the pixels ``savefig(dpi=dpi)`` gives, without its
    resolution switch and second set-up, and without touching pyplot's global backend (a
    notebook's inline plots keep working).

    Args:
        plot: A callable that draws on the matplotlib Figure it is given (a
            :class:`~drake_manip.figures.FigureRun`'s ``plot``).
        path: The PNG file to write (its folder must exist).
        title: The figure's title (``suptitle``).
        figsize: Size [in].
        dpi: Resolution [dots per inch].
    """
    import matplotlib
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from .._files import atomic_path

    with matplotlib.rc_context(_RC):
        fig = Figure(figsize=figsize, dpi=dpi)
        canvas = FigureCanvasAgg(fig)  # drawn once at the PNG's dpi: no savefig round trip
        plot(fig)
        fig.suptitle(title, fontsize=11)
        fig.tight_layout()
        with atomic_path(path) as tmp:
            canvas.print_png(tmp)
    return Path(path)


class PlotWorker:
    """A forked process that draws response plots with :func:`draw_png`.

    Made by :meth:`start`.  One plot at a time: :meth:`submit`, then :meth:`wait`.
    :meth:`close` (or leaving a ``with`` block) ends the process.
    """

    def __init__(self, pid: int, requests: int, replies: int):
        self._pid, self._requests, self._replies = pid, requests, replies
        self._sending: threading.Thread | None = None
        self._send_error: BaseException | None = None

    @classmethod
    def start(cls) -> "PlotWorker | None":
        """Forks the worker, which starts importing matplotlib at once.

        Returns None where a worker gains nothing or is not safe to fork: no ``os.fork``
        (only Linux is used), matplotlib imported already, or other threads running, Python's
        or native ones (a BLAS pool, a Meshcat server: a lock one of them holds at the fork
        would stay locked in the worker).
        """
        if not sys.platform.startswith("linux") or "matplotlib" in sys.modules:
            return None
        if threading.active_count() > 1 or len(os.listdir("/proc/self/task")) > 1:
            return None
        requests_in, requests_out = os.pipe()
        replies_in, replies_out = os.pipe()
        sys.stdout.flush()
        sys.stderr.flush()
        pid = os.fork()
        if pid == 0:  # the worker: never returns
            os.close(requests_out)
            os.close(replies_in)
            status = 1
            try:
                _serve(requests_in, replies_out)
                status = 0
            finally:
                os._exit(status)
        os.close(requests_in)
        os.close(replies_out)
        return cls(pid, requests_out, replies_in)

    @property
    def pid(self) -> int:
        """The worker's process id."""
        return self._pid

    def submit(self, plot, path, *, title: str, figsize=FIGSIZE, dpi: int = DPI) -> bool:
        """Sends a plot to draw into ``path``; False if it cannot be pickled (draw it here then).

        The message goes from a thread, so a worker still importing matplotlib does not
        hold this process up.  Arguments as for :func:`draw_png`.

        Raises:
            RuntimeError: A plot is already submitted and not waited for, or the worker is
                closed.
        """
        if self._requests is None:
            raise RuntimeError("the plot worker is closed")
        if self._sending is not None:
            raise RuntimeError("a plot is already submitted: wait() for it first")
        import cloudpickle

        try:
            message = cloudpickle.dumps((plot, os.fspath(path), str(title), tuple(figsize), int(dpi)))
        except Exception:  # a plot that holds Drake objects, a lock, a file
            return False
        self._send_error = None
        self._sending = threading.Thread(target=self._send, args=(message,), daemon=True,
                                         name="plot worker request")
        self._sending.start()
        return True

    def wait(self, timeout: float = WAIT_SECONDS) -> str | None:
        """Waits for the submitted plot: None when its PNG is written, else why it is not.

        A worker that has not answered within ``timeout`` seconds is stopped (and this worker
        closed), so a hung draw costs the command that long and no more.

        Raises:
            RuntimeError: Nothing was submitted.
        """
        if self._sending is None:
            raise RuntimeError("no plot was submitted")
        deadline = time.monotonic() + timeout
        self._sending.join(timeout)
        answered = not self._sending.is_alive() and bool(
            select.select([self._replies], [], [], max(0.0, deadline - time.monotonic()))[0])
        if not answered:
            self._stop()
            return f"the plot worker did not answer within {timeout:g} s"
        self._sending = None
        if self._send_error is not None:
            return f"the plot could not be sent: {self._send_error}"
        reply = _receive(self._replies)
        if reply is None:
            return "the plot worker ended before replying"
        return reply.decode() or None

    def close(self) -> None:
        """Ends the worker and reaps it (also when a plot is still being drawn)."""
        if self._requests is not None:
            self._stop()

    def _stop(self) -> None:
        try:
            os.kill(self._pid, signal.SIGKILL)
        except ProcessLookupError:
            pass
        os.waitpid(self._pid, 0)
        if self._sending is not None:  # its write ends on the broken pipe
            self._sending.join()
            self._sending = None
        for fd in (self._requests, self._replies):
            os.close(fd)
        self._requests = self._replies = None

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()

    def _send(self, message: bytes) -> None:
        try:
            _write_all(self._requests, _LENGTH.pack(len(message)) + message)
        except OSError as err:  # the worker is gone: wait() says so
            self._send_error = err


def _serve(requests: int, replies: int) -> None:
    """The worker's loop: each request drawn with :func:`draw_png`, its reply "" or the error."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # Ctrl-C is the command's; this ends with its pipe
    import matplotlib.backends.backend_agg  # noqa: F401  (the reason for the worker)
    import matplotlib.figure  # noqa: F401

    import cloudpickle  # noqa: F401  (its functions rebuild the plot)

    from ..loops import results  # noqa: F401  (the signals a plot holds)
    from . import plotting  # noqa: F401  (what the figures' plots call)

    while (message := _receive(requests)) is not None:
        try:
            plot, path, title, figsize, dpi = pickle.loads(message)
            draw_png(plot, path, title=title, figsize=figsize, dpi=dpi)
            reply = b""
        except Exception as err:  # told to the command, which draws the plot itself
            reply = f"{type(err).__name__}: {err}".encode()
        _write_all(replies, _LENGTH.pack(len(reply)) + reply)


def _receive(fd: int) -> bytes | None:
    """One message from ``fd``, or None at the end of the pipe."""
    head = _read_exactly(fd, _LENGTH.size)
    if head is None:
        return None
    return _read_exactly(fd, _LENGTH.unpack(head)[0])


def _read_exactly(fd: int, size: int) -> bytes | None:
    chunks, left = [], size
    while left:
        chunk = os.read(fd, min(left, 1 << 20))
        if not chunk:
            return None
        chunks.append(chunk)
        left -= len(chunk)
    return b"".join(chunks)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        view = view[os.write(fd, view):]
