# The plot worker draws the picture this process would draw, and every way it cannot help ends in a PNG drawn here.
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

# A fresh interpreter: no matplotlib yet, so PlotWorker.start forks.
SCRIPT = textwrap.dedent("""
    import os, sys, threading
    import numpy as np
    from drake_manip.output.plot_worker import PlotWorker, draw_png

    out = sys.argv[1]
    t = np.linspace(0.0, 3.0, 301)
    x = 1.0 - np.exp(-2.0 * t) * np.cos(3.0 * t)

    def plot(fig):
        ax = fig.add_subplot(1, 1, 1)
        ax.plot(t, x, label="x")
        ax.set_title("step response")
        ax.legend()

    def broken(fig):
        raise ValueError("no such signal 'y'")

    lock = threading.Lock()

    def holds_a_lock(fig):
        with lock:
            plot(fig)

    worker = PlotWorker.start()
    print("forked", worker is not None and "matplotlib" not in sys.modules)
    print("submitted", worker.submit(plot, f"{out}/worker.png", title="Fig 0"))
    print("waited", worker.wait())
    print("unpicklable", worker.submit(holds_a_lock, f"{out}/lock.png", title="Fig 0"))
    print("broken", worker.submit(broken, f"{out}/broken.png", title="Fig 0"))
    print("reply", worker.wait())

    def slow(fig):
        import time
        time.sleep(30.0)

    print("slow", worker.submit(slow, f"{out}/slow.png", title="Fig 0"))
    print("hung", worker.wait(timeout=0.5))
    pid = worker.pid
    worker.close()
    try:
        os.kill(pid, 0)
        print("reaped", False)
    except ProcessLookupError:
        print("reaped", True)
    draw_png(plot, f"{out}/here.png", title="Fig 0")
    print("after_matplotlib", PlotWorker.start())
""")


@pytest.fixture(scope="module")
def worker_run(tmp_path_factory):
    out = tmp_path_factory.mktemp("plot_worker")
    lines = subprocess.run([sys.executable, "-c", SCRIPT, str(out)], capture_output=True, text=True,
                           timeout=300, check=True,  # one BLAS thread, as `run` asks
                           env=dict(os.environ, PYTHONPATH=str(ROOT),
                                    OPENBLAS_NUM_THREADS="1")).stdout.splitlines()
    return out, dict(line.split(" ", 1) for line in lines)


def _pixels(path):
    import matplotlib.image

    return matplotlib.image.imread(path)


def test_the_worker_draws_the_picture_this_process_draws(worker_run):
    import numpy as np

    out, said = worker_run
    assert said["forked"] == "True"
    assert said["submitted"] == "True" and said["waited"] == "None"
    worker, here = _pixels(out / "worker.png"), _pixels(out / "here.png")
    assert worker.shape == here.shape == (550, 880, 4)  # 8 x 5 in at 110 dpi
    assert np.array_equal(worker, here)


def test_a_plot_that_cannot_be_pickled_is_refused_at_once(worker_run):
    out, said = worker_run
    assert said["unpicklable"] == "False"
    assert not (out / "lock.png").exists()


def test_a_failed_draw_is_told_with_its_error_and_the_worker_is_reaped(worker_run):
    out, said = worker_run
    assert said["broken"] == "True"
    assert said["reply"] == "ValueError: no such signal 'y'"
    assert not any(out.glob("*broken*"))  # nothing half-written
    assert said["reaped"] == "True"


def test_no_worker_once_matplotlib_is_imported(worker_run):
    assert worker_run[1]["after_matplotlib"] == "None"


def test_no_worker_while_a_native_thread_runs():
    """A thread Python's threading module does not know (as a BLAS pool or a Meshcat server)."""
    check = ("import _thread, time\nfrom drake_manip.output.plot_worker import PlotWorker\n"
             "_thread.start_new_thread(time.sleep, (5.0,))\ntime.sleep(0.05)\n"
             "import threading\nprint(threading.active_count(), PlotWorker.start())")
    out = subprocess.run([sys.executable, "-c", check], capture_output=True, text=True, timeout=120,
                         check=True, env=dict(os.environ, PYTHONPATH=str(ROOT))).stdout.split()
    assert out == ["1", "None"]


def test_a_failed_worker_draw_is_drawn_here_and_its_error_raised(tmp_path):
    from figure_fixtures import pd_goal_figure

    from drake_manip.figures.runner import run_figure, write_figure

    class RefusingWorker:  # a worker whose draw failed
        def submit(self, plot, path, *, title):
            self.submitted = path
            return True

        def wait(self):
            return "OSError: the worker could not write"

    figure = pd_goal_figure()
    run = run_figure(figure, None, duration=0.5).run
    worker = RefusingWorker()
    files = write_figure(figure, run, tmp_path / figure.name, analysis=False, plot_worker=worker)
    assert worker.submitted.name == "response.png"
    assert files["plot"].stat().st_size > 10_000  # drawn here instead

    def broken(fig):
        raise ValueError("no such signal 'y'")

    run.plot = broken
    with pytest.raises(ValueError, match="no such signal"):
        write_figure(figure, run, tmp_path / "again", analysis=False, plot_worker=RefusingWorker())
    assert not (tmp_path / "again").exists()


def test_run_writes_the_same_picture_as_drawing_in_this_process(tmp_path):
    import numpy as np

    from drake_manip.figures import get_figure
    from drake_manip.figures.runner import run_figure, write_figure

    subprocess.run([sys.executable, "-m", "drake_manip", "run", "fig7_09", "--duration", "3",
                    "--out", str(tmp_path / "cli")], capture_output=True, timeout=300, check=True,
                   env=dict(os.environ, PYTHONPATH=str(ROOT)))
    figure = get_figure("fig7_09")
    run = run_figure(figure, None, duration=3.0).run
    write_figure(figure, run, tmp_path / "here" / "fig7_09", analysis=False)
    assert np.array_equal(_pixels(tmp_path / "cli" / "fig7_09" / "response.png"),
                          _pixels(tmp_path / "here" / "fig7_09" / "response.png"))



def test_a_hung_draw_is_stopped_after_the_timeout(worker_run):
    out, said = worker_run
    assert said["slow"] == "True"
    assert said["hung"] == "the plot worker did not answer within 0.5 s"
    assert said["reaped"] == "True" and not (out / "slow.png").exists()
