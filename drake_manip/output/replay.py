# 3D replays of simulations: Drake's Meshcat recording saved as one self-contained HTML file.
"""Meshcat replays that work offline.

Drake's Meshcat serves a 3D view on localhost (``StartMeshcat``, no network
needed).  A :class:`~pydrake.geometry.MeshcatVisualizer` in the Diagram can
record every frame it would draw (``StartRecording``); published as an
animation (``PublishRecording``), the whole scene with its timeline is
exported by ``Meshcat.StaticHtml()`` as a single HTML file (about 2.3 MB,
scripts included) that any browser plays without a server or network.

Typical use::

    loop = LoopBuilder("my run")
    plant, scene_graph, _ = add_model_to_builder(loop.builder, "iiwa14")
    replay = Replay(loop.builder, scene_graph)
    ...                                   # controller, logs
    control_loop = loop.build(plant)
    with replay.recording():
        result = control_loop.simulate(2.0)
    replay.write("out/fig7_21/replay.html")

One Meshcat server is started per process and shared (:func:`shared_meshcat`).
"""

from __future__ import annotations

import contextlib
from pathlib import Path

from .._checks import check_positive

__all__ = ["Replay", "REPLAY_FILE", "shared_meshcat"]

REPLAY_FILE = "replay.html"
"""File name of a figure's replay inside its output folder."""

_MESHCAT = None


def shared_meshcat():
    """The process's Meshcat server, started on first use (localhost, no network)."""
    global _MESHCAT
    if _MESHCAT is None:
        import logging

        from pydrake.geometry import StartMeshcat

        # Drake logs the server's URL at INFO; the replay's HTML file is what a user opens.
        drake_log = logging.getLogger("drake")
        level = drake_log.level
        drake_log.setLevel(max(logging.WARNING, drake_log.getEffectiveLevel()))
        try:
            _MESHCAT = StartMeshcat()
        finally:
            drake_log.setLevel(level)
    return _MESHCAT


class Replay:
    """Records a Diagram's SceneGraph through Meshcat and exports the recording as HTML.

    Args:
        builder: The DiagramBuilder holding ``scene_graph`` (before ``Build``).
        scene_graph: The SceneGraph the plant's geometry is registered with.
        meshcat: A Meshcat to draw into (default :func:`shared_meshcat`).
        publish_period: Time between recorded frames [s] (default 1/30).
        name: Name of the visualizer system in the Diagram.
    """

    def __init__(self, builder, scene_graph, *, meshcat=None, publish_period=1.0 / 30.0,
                 name="meshcat"):
        from pydrake.geometry import MeshcatVisualizer, MeshcatVisualizerParams

        self.meshcat = shared_meshcat() if meshcat is None else meshcat
        params = MeshcatVisualizerParams()
        params.publish_period = check_positive("publish_period", publish_period)
        self.visualizer = MeshcatVisualizer.AddToBuilder(builder, scene_graph, self.meshcat,
                                                         params)
        self.visualizer.set_name(name)
        self._html = None

    @contextlib.contextmanager
    def recording(self):
        """Records the frames drawn inside the ``with`` block, then publishes them."""
        self.meshcat.Delete()
        self.visualizer.DeleteRecording()
        self.visualizer.StartRecording(False)
        try:
            yield self
        finally:
            self.visualizer.StopRecording()
            self.visualizer.PublishRecording()
            self._html = self.meshcat.StaticHtml()

    @property
    def html(self) -> str:
        """The self-contained HTML of the last recording.

        Raises:
            RuntimeError: Nothing was recorded yet.
        """
        if self._html is None:
            raise RuntimeError("nothing recorded yet: simulate inside Replay.recording()")
        return self._html

    def write(self, path) -> Path:
        """Writes the last recording's HTML to ``path`` and returns it."""
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(self.html, encoding="utf-8")
        return path
