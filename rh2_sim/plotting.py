"""Figures for files, without pyplot: nothing selects or switches matplotlib's backend.

``fig = new_figure(figsize=(w_in, h_in)); axes = fig.subplots(...); fig.savefig(path)``
renders with the file format's own canvas (Agg for PNG), so it works headless and leaves
an interactive session's backend and open figures alone; there is nothing to close.
"""

from __future__ import annotations

from matplotlib.figure import Figure

__all__ = ["new_figure"]


def new_figure(**kwargs) -> Figure:
    """A figure not managed by pyplot; ``kwargs`` are :class:`matplotlib.figure.Figure`'s
    (``figsize`` in inches, ``layout="constrained"``, ...)."""
    return Figure(**kwargs)
