"""wec: oscillating-body wave energy converters, from geometry to power, at Rust speed.

The Python face of the ``wec`` Rust workspace. Hydrodynamic data are ``xarray`` datasets
in Capytaine's layout; arrays are numpy arrays; a case is the same validated model as
``wec run CASE.toml``.

Functions and classes
---------------------
read_hydro, write_hydro
    Hydrodynamic coefficients from and to every format ``wec`` reads and writes.
Case, Result
    A case (file, TOML text or dict) and the outcome of its run (the summary of
    ``wec run --json``, time series as numpy arrays or an xarray Dataset).
freq, time
    One body in the frequency or time domain, mirroring ``wec freq`` and ``wec time``.
bem, mesh
    The boundary-element solver on generated bodies, mesh files or numpy meshes.
sweep, SweepResult
    Power matrices and MAEP over sea states, in Rust threads or on a Dask cluster.
"""
from . import mesh
from ._bem import bem
from ._case import Case, Result, freq, time
from ._hydro import read_hydro, write_hydro
from ._sweep import SweepResult, sweep
from ._wec import __version__

__all__ = ["sweep", "SweepResult", "bem", "mesh", "Case", "Result", "freq", "time", "read_hydro", "write_hydro", "__version__"]
