"""Plots of the paper's figures: time histories (2-3), eigenvalues over speed (4), the
critical mode shape, sensitivities, stability maps (5-10) and the bifurcation diagram of
nonlinear hunting, with matplotlib (the optional ``plot`` extra).

Every plot function draws one panel: it takes the data first, options as keywords, an
optional ``ax=`` to draw into (default: a new figure from ``matplotlib.pyplot``), and
returns the matplotlib Axes it drew on. A figure of several panels (the paper's
figures 2-3 show four coordinates) is one call per Axes; a keyword selects the panel
(``coordinate=`` of :func:`plot_time_history`, ``kind=`` of :func:`plot_eigenvalues`).

matplotlib is imported only when a plot function is called, so ``import bogie_rs`` works
without it; a plot call without matplotlib raises an ``ImportError`` that names the extra
(``pip install "bogie_rs[plot]"``). The eigenvalues are followed across speed by
:func:`bogie_rs.track_modes` (module :mod:`bogie_rs.tracking`, no matplotlib needed).
"""

from .bars import LOWERS_COLOUR, RAISES_COLOUR, plot_mode_shape, plot_sensitivities
from .bifurcation import SPECIAL_MARKERS, plot_bifurcation_diagram
from .contours import MAP_STABLE_COLOUR, MAP_UNSTABLE_COLOUR, plot_stability_map
from .eigen import STABLE_COLOUR, plot_eigenvalues
from .history import plot_time_history

__all__ = [
    "LOWERS_COLOUR",
    "MAP_STABLE_COLOUR",
    "MAP_UNSTABLE_COLOUR",
    "RAISES_COLOUR",
    "SPECIAL_MARKERS",
    "STABLE_COLOUR",
    "plot_bifurcation_diagram",
    "plot_eigenvalues",
    "plot_mode_shape",
    "plot_sensitivities",
    "plot_stability_map",
    "plot_time_history",
]
