"""``wec.sweep``: power matrices and MAEP over sea states, in Rust threads or on Dask."""
from __future__ import annotations

import json
import os
from typing import Any, Dict, Optional

import numpy as np

from . import _wec
from ._progress import cells_bar


class SweepResult:
    """The result of :func:`sweep`: the same object ``wec sweep --out`` writes.

    Attributes
    ----------
    raw : dict
        The whole result (``meta``, ``cells``, ``power_matrix``, ``maep_kwh``, ...).
    maep_kwh : float or None
        Mean annual energy production sum(P f) * 8766 h [kWh/yr].
    mean_power : float or None
        Weighted mean power sum(P f) [W].
    """

    def __init__(self, text: str):
        self.json_text = text
        self.raw: Dict[str, Any] = json.loads(text)
        self.maep_kwh: Optional[float] = self.raw.get("maep_kwh")
        self.mean_power: Optional[float] = self.raw.get("mean_power")

    def power_matrix(self, quantity: str = "mean_power"):
        """The power matrix as a ``pandas.DataFrame``: rows Hs bins, columns Te bins.

        Parameters
        ----------
        quantity : {"mean_power", "occurrence", "capture_length", "energy_flux"}
            Mean absorbed power [W], occurrence (fraction of the year), capture length [m]
            or energy flux J [W/m] of each bin (NaN where no cell).
        """
        import pandas as pd

        pm = self.raw["power_matrix"]
        hs, te = pm["hs_edges"], pm["te_edges"]
        values = np.array([[np.nan if v is None else v for v in row] for row in pm[quantity]], dtype=float)
        rows = pd.IntervalIndex.from_breaks(hs, closed="left", name="hs")
        cols = pd.IntervalIndex.from_breaks(te, closed="left", name="te")
        return pd.DataFrame(values, index=rows, columns=cols)

    def cells(self):
        """One row per cell (index, hs, te, tp, weight, mean power, ...) as a DataFrame."""
        import pandas as pd

        return pd.json_normalize(self.raw["cells"])

    def __eq__(self, other: object) -> bool:
        return isinstance(other, SweepResult) and self.raw == other.raw

    def __repr__(self) -> str:
        return f"<wec.SweepResult {len(self.raw['cells'])} cells, MAEP {self.maep_kwh} kWh/yr>"


def _csv_text(sea_states) -> str:
    if isinstance(sea_states, (str, os.PathLike)):
        with open(sea_states, encoding="utf-8") as f:
            return f.read()
    if hasattr(sea_states, "to_csv"):
        return sea_states.to_csv(index=False)
    if isinstance(sea_states, dict):
        import pandas as pd

        return pd.DataFrame(sea_states).to_csv(index=False)
    raise TypeError("sea_states: expected a pandas DataFrame, a dict of columns or a CSV path")


def _case_source(case):
    """(path, TOML text) of the case, for its ``[sweep]`` table (grid and defaults)."""
    src = getattr(case, "_source", None)
    if src is None:
        return None
    kind, x, base = src
    if kind == "file":
        with open(x, encoding="utf-8") as f:
            return (x, f.read())
    if kind == "toml":
        return (os.path.join(base, "<string>"), x)
    return (os.path.join(base, "<dict>"), _wec.Case.toml_of_json(x))


def _shard(case, csv: Optional[str], opts: Dict[str, Any], k: int, n: int) -> str:
    """One Dask task: shard k of n of the sweep (runs in a worker; returns JSON text)."""
    return _wec.sweep_run(case._case, csv, _case_source(case), shard=(k, n), **opts)


def sweep(case, sea_states=None, client=None, *, optimize: Optional[str] = None, width: Optional[float] = None,
          rated_power: Optional[float] = None, seeds: Optional[int] = None, chunks: Optional[int] = None,
          progress=None) -> SweepResult:
    """Sweep a case over sea states: power matrix (IEC TS 62600-100), capture length, MAEP.

    The sweep library of ``wec sweep`` (``wec_case::sweep``): each cell is the case in that
    sea state (seed derived from the case seed and the cell index only), optionally with its
    PTO optimised per cell.

    Parameters
    ----------
    case : wec.Case
        The device (its ``[waves]`` are replaced by each cell's sea state).
    sea_states : pandas.DataFrame, dict of columns, or CSV path, optional
        Columns ``hs`` [m], ``te`` or ``tp`` [s], ``weight`` (fraction of the year or
        hours; normalised), optionally ``gamma``. Default: the case's ``[sweep]`` grid.
    client : distributed.Client, optional
        None: all cells in Rust threads here. A Dask client: ``chunks`` tasks, each one
        shard of the cells (``wec sweep --shard K/N``), merged into a result identical bit
        for bit to the local one. The case is shipped as its source (file path, TOML text
        or dict), so its files must be readable on the workers at the same paths.
    optimize : {"damping", "damping,stiffness", "control-g", "force"}, optional
        Per-cell optimisation. This and the next settings default to the case's
        ``[sweep]`` table, as for ``wec sweep``.
    width : float, optional
        Device width [m] for the capture-length ratio.
    rated_power : float, optional
        Rated power [W] for the capacity factor and the clipped MAEP.
    seeds : int, optional
        Seeds per cell (time domain).
    chunks : int, optional
        Number of Dask tasks (default: twice the number of workers, at most one per cell).
    progress : bool or callable, optional
        Local run: a tqdm bar of cells (when installed) or ``progress(cells_done)``.

    Returns
    -------
    SweepResult
    """
    csv = None if sea_states is None else _csv_text(sea_states)
    opts = dict(optimize=optimize, width=width, rated_power=rated_power, seeds=seeds)
    n_cells = max(1, len([line for line in csv.splitlines() if line.strip()]) - 1) if csv else None
    if client is None:
        with cells_bar(progress, n_cells) as cb:
            return SweepResult(_wec.sweep_run(case._case, csv, _case_source(case), progress=cb, **opts))
    n_workers = max(1, len(client.scheduler_info().get("workers", {})))
    n = max(1, min(n_cells, chunks or 2 * n_workers))
    futures = [client.submit(_shard, case, csv, opts, k, n, pure=False) for k in range(1, n + 1)]
    parts = client.gather(futures)
    return SweepResult(_wec.sweep_merge(parts, case._case))
