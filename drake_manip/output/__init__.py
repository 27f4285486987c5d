# What a user looks at: diagram pictures, plots, replays and the gallery.
"""What a user looks at: diagram pictures, plots, replays and the gallery.
"""

from .export import (PREVIEW_DURATION, export_figure_diagram, figure_diagram, figure_picture)
from .gallery import (GALLERY_FILE, gallery_html, load_summaries, write_gallery)
from .graphviz import (diagram_dot, render_dot, save_diagram)
from .plotting import (PREDICTED_STYLE, finish_axes, plot_prediction, plot_simulated)
from .replay import (REPLAY_FILE, Replay, shared_meshcat)

__all__ = ['GALLERY_FILE', 'PREDICTED_STYLE', 'PREVIEW_DURATION', 'REPLAY_FILE', 'Replay', 'diagram_dot', 'export_figure_diagram', 'figure_diagram', 'figure_picture', 'finish_axes', 'gallery_html', 'load_summaries', 'plot_prediction', 'plot_simulated', 'render_dot', 'save_diagram', 'shared_meshcat', 'write_gallery']
