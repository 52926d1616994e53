"""``wec.bem``: the boundary-element solver on a body, into a Capytaine-layout dataset."""
from __future__ import annotations

import os
from typing import Optional, Sequence, Union

import numpy as np

from . import _wec
from ._hydro import _dataset

WATER_DENSITY = 1025.0
GRAVITY = 9.81


def bem(mesh, omega=None, *, period=None, wave_direction: Union[float, Sequence[float]] = 0.0,
        density: float = WATER_DENSITY, gravity: float = GRAVITY, depth: Optional[float] = None,
        dofs: Optional[Sequence[str]] = None, rotation_centre: Optional[Sequence[float]] = None,
        name: str = "body", infinite_frequency: bool = True):
    """Radiation and diffraction of one floating body by ``wec``'s BEM solver.

    Constant panels with the exact free-surface Green function (deep or finite depth),
    symmetry exploited, irregular frequencies removed by an interior lid (MODEL.md §2;
    the coefficients of (3.17)-(3.24)). The same solver and mesh as ``wec bem``.

    Parameters
    ----------
    mesh : wec.mesh.Body, str or os.PathLike, or (vertices, faces)
        A body from :mod:`wec.mesh` (e.g. ``wec.mesh.hemisphere(radius=5)``), a mesh file
        (``.stl``, ``.gdf``, ``.dat``), or a tuple of numpy vertices (n, 3) and faces.
    omega : array_like, optional
        Angular frequencies [rad/s], > 0.
    period : array_like, optional
        Wave periods [s] instead of ``omega``.
    wave_direction : float or sequence, default 0
        Headings beta [rad] (direction of propagation from +x towards +y).
    density, gravity : float
        rho [kg/m^3] (default 1025) and g [m/s^2] (default 9.81).
    depth : float, optional
        Water depth h [m]; deep water when None or inf.
    dofs : sequence of str, optional
        Active modes (surge, sway, heave, roll, pitch, yaw); default all six.
    rotation_centre : (x, y, z), optional
        Point rotations and moments are taken about [m] (default the origin).
    name : str
        Body name.
    infinite_frequency : bool, default True
        Also compute A(inf) (``added_mass_infinite_frequency``).

    Returns
    -------
    xarray.Dataset
        Capytaine's layout as :func:`wec.read_hydro` (``excitation_force`` =
        ``Froude_Krylov_force + diffraction_force``, exp(-i omega t)); attrs ``n_panels``,
        ``seconds_per_frequency``, ``mesh``.

    Raises
    ------
    ValueError
        Bad mesh, frequencies or options (the library's message).
    """
    from . import mesh as _mesh

    if isinstance(mesh, _wec.Body):
        body = mesh
    elif isinstance(mesh, (str, os.PathLike)):
        body = _mesh.from_file(mesh)
    elif isinstance(mesh, tuple) and len(mesh) == 2:
        body = _mesh.from_arrays(*mesh)
    else:
        raise TypeError("mesh: expected a wec.mesh body, a mesh file path or (vertices, faces)")
    if (omega is None) == (period is None):
        raise ValueError("give omega (rad/s) or period (s), not both or neither")
    if omega is None:
        p = np.atleast_1d(np.asarray(period, dtype=float))
        for i, t in enumerate(p):
            if not (np.isfinite(t) and t > 0):
                raise ValueError(f"period[{i}] = {t} is out of range: expected a finite number > 0 (s)")
        omega = 2 * np.pi / p
    w = [float(x) for x in np.atleast_1d(np.asarray(omega, dtype=float))]
    headings = [float(np.degrees(b)) for b in np.atleast_1d(np.asarray(wave_direction, dtype=float))]
    rc = None if rotation_centre is None else [float(x) for x in rotation_centre]
    if rc is not None and len(rc) != 3:
        raise ValueError("rotation_centre must be three numbers x, y, z")
    d = _wec.bem(body, w, headings, float(density), float(gravity),
                 None if depth is None else float(depth), None if dofs is None else list(dofs),
                 rc, name, infinite_frequency)
    ds = _dataset(d)
    ds.attrs["n_panels"] = d["n_panels"]
    ds.attrs["seconds_per_frequency"] = d["seconds_per_frequency"]
    ds.attrs["mesh"] = d["description"]
    return ds
