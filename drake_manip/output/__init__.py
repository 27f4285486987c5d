# What a user looks at: diagram pictures, plots, replays and the gallery.
"""What a user looks at: diagram pictures, plots, replays and the gallery.
"""

from .._lazy import lazy_exports

# Each public name and the module it is imported from on first use (module __getattr__), so that
# drawing a control picture does not import the gallery, the exports or the replays.
_HOMES = {
    "PREVIEW_DURATION": "export", "export_figure_diagram": "export", "figure_diagram": "export",
    "figure_picture": "export", "GALLERY_FILE": "gallery", "gallery_html": "gallery",
    "load_summaries": "gallery", "write_gallery": "gallery", "control_diagram": "control_picture",
    "mermaid": "control_picture", "diagram_dot": "graphviz", "diagram_picture": "graphviz",
    "render_dot": "graphviz", "save_diagram": "graphviz", "PREDICTED_STYLE": "plotting",
    "finish_axes": "plotting", "plot_prediction": "plotting", "plot_simulated": "plotting",
    "REPLAY_FILE": "replay", "Replay": "replay", "shared_meshcat": "replay",
}


# Each name is imported from its module on first use.
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)


__all__ = sorted(_HOMES)  # the public names are the table's
