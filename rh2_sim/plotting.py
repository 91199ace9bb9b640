"""What every figure of rh2-sim shares: figures made without pyplot, legends placed beside
or below the axes (never on the data) and phase bands named along the top of the axes.

``fig = new_figure(figsize=(w_in, h_in)); axes = fig.subplots(...); fig.savefig(path)``
renders with the file format's own canvas (Agg for PNG), so nothing selects or switches
matplotlib's backend: it works headless and leaves an interactive session's backend and
open figures alone; there is nothing to close.
"""

from __future__ import annotations

from collections.abc import Mapping

from matplotlib.figure import Figure

__all__ = ["new_figure", "legend_beside", "label_bands"]


def new_figure(**kwargs) -> Figure:
    """A figure not managed by pyplot; ``kwargs`` are :class:`matplotlib.figure.Figure`'s
    (``figsize`` in inches, ``layout="constrained"``, ...)."""
    return Figure(**kwargs)


def legend_beside(ax, handles=None, labels=None, **kw):
    """A legend to the right of ``ax``, outside its data area (constrained or tight layout
    makes room for it)."""
    args = () if handles is None else (handles, labels)
    opts = dict(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0, fontsize=8)
    opts.update(kw)
    return ax.legend(*args, **opts)


def label_bands(ax, bands: Mapping[str, tuple[float, float]], fontsize: float = 7):
    """Name each shaded band [start, stop] (in ``ax``'s x units) on a secondary x-axis along
    the top of ``ax``, outside its data area; ``snake_case`` names are written with spaces
    and a line break. Returns the secondary axis."""
    top = ax.secondary_xaxis("top")
    mids = [0.5 * (a + b) for a, b in bands.values()]
    names = [name.replace("_", " ") for name in bands]
    names = ["\n".join(n.rsplit(" ", 1)) if len(n) > 10 else n for n in names]
    top.set_xticks(mids, names, fontsize=fontsize)
    top.tick_params(axis="x", length=0, pad=2)
    return top
