"""The one plotting path: a matplotlib ``Figure`` on its own Agg canvas.

No pyplot, so no global state, no backend switch (``matplotlib.use``) and no display
needed; figures are written with :func:`hydrajax.files.write_figure`.  matplotlib is
imported only when a figure is made, so commands that plot nothing do not pay for it.
"""

from __future__ import annotations

from typing import Any


def figure(size_in: tuple[float, float], *, layout: str | None = "constrained") -> Any:
    """A new ``matplotlib.figure.Figure`` of ``size_in`` inches with an Agg canvas.

    Args:
        size_in: (width, height) in inches.
        layout: matplotlib layout engine ("constrained", "tight" or None).
    """
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size_in, layout=layout)
    FigureCanvasAgg(fig)
    return fig


def save(fig: Any, path: Any, **kwargs: Any) -> None:
    """Write ``fig`` as PNG to ``path`` atomically (see :func:`hydrajax.files.write_figure`)."""
    from hydrajax.files import write_figure

    write_figure(fig, path, **kwargs)
