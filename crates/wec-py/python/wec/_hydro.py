"""Hydrodynamic data as xarray datasets in Capytaine's layout: :func:`read_hydro`, :func:`write_hydro`."""
from __future__ import annotations

import os
from typing import Any, Dict, Optional, Union

import numpy as np

from . import _wec

PathLike = Union[str, "os.PathLike[str]"]

#: Variables of the dataset, as Capytaine names them.
VARIABLES = (
    "added_mass",
    "radiation_damping",
    "excitation_force",
    "Froude_Krylov_force",
    "diffraction_force",
    "hydrostatic_stiffness",
    "inertia_matrix",
)

_RAD = ("omega", "radiating_dof", "influenced_dof")
_EXC = ("omega", "wave_direction", "influenced_dof")
_STATIC = ("influenced_dof", "radiating_dof")
_LIMITS = ("radiating_dof", "influenced_dof")


def _xarray():
    try:
        import xarray
    except ImportError as e:  # pragma: no cover - depends on the environment
        raise ImportError("wec's dataset functions need xarray: pip install xarray") from e
    return xarray


def _dataset(d: Dict[str, Any]):
    """An ``xarray.Dataset`` in Capytaine's layout from the dict of ``wec._wec``."""
    xr = _xarray()
    dofs = np.array(d["dof_names"], dtype=object)
    omega = d["omega"]
    k = d["wavenumber"]
    coords = {
        "omega": ("omega", omega, {"units": "rad/s", "long_name": "angular frequency"}),
        "freq": ("omega", omega / (2 * np.pi), {"units": "Hz"}),
        "period": ("omega", 2 * np.pi / omega, {"units": "s"}),
        "wavenumber": ("omega", k, {"units": "rad/m"}),
        "wavelength": ("omega", 2 * np.pi / k, {"units": "m"}),
        "radiating_dof": ("radiating_dof", dofs),
        "influenced_dof": ("influenced_dof", dofs.copy()),
        "wave_direction": ("wave_direction", d["wave_direction"], {"units": "rad"}),
        "rho": ((), d["rho"], {"units": "kg/m^3"}),
        "g": ((), d["g"], {"units": "m/s^2"}),
        "water_depth": ((), d["water_depth"], {"units": "m"}),
        "forward_speed": ((), 0.0, {"units": "m/s"}),
    }
    bodies = list(d["body_names"])
    if len(bodies) == 1:
        coords["body_name"] = ((), bodies[0])
    data_vars = {
        "added_mass": (_RAD, d["added_mass"], {"long_name": "added mass A(omega)"}),
        "radiation_damping": (_RAD, d["radiation_damping"], {"long_name": "radiation damping B(omega)"}),
        "excitation_force": (_EXC, d["excitation_force"], {"long_name": "excitation per unit wave amplitude"}),
        "hydrostatic_stiffness": (_STATIC, d["hydrostatic_stiffness"]),
        "inertia_matrix": (_STATIC, d["inertia_matrix"]),
    }
    for name in ("Froude_Krylov_force", "diffraction_force"):
        if name in d:
            data_vars[name] = (_EXC, d[name])
    for name in ("added_mass_infinite_frequency", "added_mass_zero_frequency"):
        if name in d:
            data_vars[name] = (_LIMITS, d[name])
    ds = xr.Dataset(data_vars, coords=coords)
    ds = ds.assign_coords(
        body=("body", np.array(bodies, dtype=object)),
        rotation_center=(("body", "space_coordinate"), d["rotation_center"]),
        center_of_mass=(("body", "space_coordinate"), d["center_of_mass"]),
        center_of_buoyancy=(("body", "space_coordinate"), d["center_of_buoyancy"]),
        displaced_volume=("body", d["displaced_volume"]),
        space_coordinate=("space_coordinate", np.array(["x", "y", "z"], dtype=object)),
    )
    ds.attrs["source"] = d["source"]
    ds.attrs["convention"] = "exp(-i omega t) (Capytaine); phases relative to the incident elevation at the origin"
    ds.attrs["wec_version"] = _wec.__version__
    return ds


def read_hydro(
    path: PathLike,
    *,
    density: Optional[float] = None,
    gravity: Optional[float] = None,
    force: bool = False,
):
    """Read hydrodynamic coefficients from any file format ``wec`` reads.

    The format is detected as ``wec hydro show`` does: HydroData JSON, WAMIT outputs
    (``.out``/``.1``/``.3``/``.hst``), a NEMOH directory, AQWA ``.AH1``, Capytaine NetCDF
    (classic or NetCDF-4) and WEC-Sim BEMIO ``.h5``. The data pass the same import checks
    as in the CLI.

    Parameters
    ----------
    path : str or os.PathLike
        The file (a WAMIT prefix or any of its files; a NEMOH directory).
    density : float, optional
        Water density rho [kg/m^3] for formats that carry none (WAMIT; default 1000).
    gravity : float, optional
        Override of g [m/s^2] for WAMIT (default: the ``.out`` header).
    force : bool, default False
        Accept data the import checks call unusable.

    Returns
    -------
    xarray.Dataset
        Capytaine's layout: ``added_mass``, ``radiation_damping`` (omega, radiating_dof,
        influenced_dof) [kg, kg/s, and kg m, kg m^2 for rotations], ``excitation_force``
        (and ``Froude_Krylov_force``, ``diffraction_force`` where the format keeps them
        apart) (omega, wave_direction, influenced_dof), complex, per unit wave amplitude
        [N/m], in Capytaine's ``exp(-i omega t)`` convention; ``hydrostatic_stiffness`` and
        ``inertia_matrix`` (influenced_dof, radiating_dof); A(inf) and A(0) where known as
        ``added_mass_infinite_frequency`` / ``added_mass_zero_frequency``; coordinates
        ``omega`` [rad/s], ``freq``, ``period``, ``wavenumber``, ``wavelength``,
        ``radiating_dof``, ``influenced_dof``, ``wave_direction`` [rad], ``rho``, ``g``,
        ``water_depth`` (``inf`` for deep water).

    Raises
    ------
    ValueError
        The file is unreadable or its data fail the checks (the CLI's message).

    Examples
    --------
    >>> ds = wec.read_hydro("data/rm3/rm3.out")            # doctest: +SKIP
    >>> ds.added_mass.sel(radiating_dof="float__Heave", influenced_dof="float__Heave")  # doctest: +SKIP
    """
    d = _wec.read_hydro(os.fspath(path), density, gravity, force)
    return _dataset(d)


def _merge_complex(da):
    """Complex values from a variable split on a ``complex`` dimension (``re``, ``im``)."""
    if "complex" not in da.dims:
        return da
    labels = [str(x) for x in da["complex"].values] if "complex" in da.coords else ["re", "im"]
    re = da.isel(complex=labels.index("re"))
    im = da.isel(complex=labels.index("im"))
    return re + 1j * im


def _scalar(ds, name: str) -> float:
    if name in ds.variables:
        return float(np.asarray(ds[name].values).reshape(-1)[0])
    if name in ds.attrs:
        return float(ds.attrs[name])
    raise ValueError(f"the dataset has no {name} (coordinate, variable or attribute)")


def _to_dict(ds) -> Dict[str, Any]:
    """The dict ``wec._wec.write_hydro`` takes, from a dataset in Capytaine's layout."""
    for name in ("added_mass", "radiation_damping", "omega", "radiating_dof", "influenced_dof"):
        if name not in ds.variables:
            raise ValueError(f"the dataset has no {name}: not in Capytaine's layout")
    rad = [str(x) for x in ds["radiating_dof"].values]
    missing = [r for r in rad if r not in {str(x) for x in ds["influenced_dof"].values}]
    if missing:
        raise ValueError(f"radiating DOFs {missing} are not among the influenced DOFs")
    ds = ds.sel(influenced_dof=rad)
    omega = np.asarray(ds["omega"].values, dtype=float)
    regular = np.isfinite(omega) & (omega > 0)
    d: Dict[str, Any] = {"dof_names": rad}

    def table(name, dims, complex_=False):
        da = _merge_complex(ds[name])
        extra = [x for x in da.dims if x not in dims]
        if extra:
            raise ValueError(f"{name} has dimensions {da.dims}; expected {dims}")
        da = da.transpose(*dims)
        return np.ascontiguousarray(da.values, dtype=complex if complex_ else float)

    am = table("added_mass", _RAD)
    # Rows of unsolved problems (NaN fill, as Capytaine leaves them) are dropped, as the
    # NetCDF reader of wec_hydro does, and said so in the provenance.
    rd = table("radiation_damping", _RAD)
    solved = np.isfinite(am).all(axis=(1, 2)) & np.isfinite(rd).all(axis=(1, 2))
    for name in ("excitation_force", "Froude_Krylov_force", "diffraction_force"):
        if name in ds.variables:
            solved &= np.isfinite(table(name, _EXC, True)).all(axis=(1, 2))
    dropped = omega[regular & ~solved]
    regular &= solved
    d["added_mass"] = am[regular]
    d["radiation_damping"] = rd[regular]
    d["omega"] = np.ascontiguousarray(omega[regular])
    for w, key in ((0.0, "added_mass_zero_frequency"), (np.inf, "added_mass_infinite_frequency")):
        rows = np.nonzero(omega == w)[0]
        if len(rows) and np.isfinite(am[rows[0]]).all():
            d[key] = np.ascontiguousarray(am[rows[0]])
        elif key in ds.variables:
            d[key] = table(key, _LIMITS)
    if "wave_direction" in ds.variables:
        d["wave_direction"] = np.ascontiguousarray(np.atleast_1d(ds["wave_direction"].values), dtype=float)
    else:
        raise ValueError("the dataset has no wave_direction")
    if "excitation_force" in ds.variables:
        exc = table("excitation_force", _EXC, True)
    elif "Froude_Krylov_force" in ds.variables and "diffraction_force" in ds.variables:
        exc = table("Froude_Krylov_force", _EXC, True) + table("diffraction_force", _EXC, True)
    else:
        raise ValueError("the dataset has no excitation_force (nor Froude_Krylov_force and diffraction_force)")
    d["excitation_force"] = np.ascontiguousarray(exc[regular])
    for name in ("hydrostatic_stiffness", "inertia_matrix"):
        if name in ds.variables:
            d[name] = table(name, _STATIC)
    for name in ("rho", "g", "water_depth"):
        d[name] = _scalar(ds, name)
    if "body_name" in ds.variables and ds["body_name"].ndim == 0:
        d["body_name"] = str(ds["body_name"].values)
    if "rotation_center" in ds.variables and ds["rotation_center"].ndim == 2:
        d["rotation_center"] = np.ascontiguousarray(ds["rotation_center"].values, dtype=float)
    source = str(ds.attrs.get("source", "xarray dataset (Python)"))
    if "capytaine_version" in ds.attrs:
        source = f"Capytaine {ds.attrs['capytaine_version']} dataset (Python)"
    if len(dropped):
        source += f" (dropped {len(dropped)} frequencies with unsolved NaN values: {list(dropped)} rad/s)"
    d["source"] = source
    return d


def write_hydro(ds, path: PathLike, *, format: Optional[str] = None, force: bool = False) -> None:
    """Write a dataset in Capytaine's layout to any format ``wec`` writes.

    Parameters
    ----------
    ds : xarray.Dataset
        A dataset from :func:`read_hydro` or :func:`wec.bem`, a Capytaine dataset
        (``cpt.assemble_dataset``), or ``xarray.open_dataset`` of a Capytaine NetCDF file
        (complex values split on a ``complex`` dimension are merged; rows at omega = 0 and
        omega = inf become A(0) and A(inf)). Dimension order does not matter: axes are
        matched by name.
    path : str or os.PathLike
        Output file. Written to a temporary file and renamed into place, so no reader sees
        a half-written file.
    format : {"json", "wamit", "nc", "h5"}, optional
        Default from the extension, as ``wec convert``: ``.json``, ``.nc`` (Capytaine
        NetCDF, classic CDF-2), ``.h5`` (BEMIO, with the radiation IRF and state space),
        ``.out``/``.1`` or none (WAMIT ``.1 .3 .hst .mmx .out``).
    force : bool, default False
        Write data the import checks call unusable.

    Raises
    ------
    ValueError
        The dataset is not in Capytaine's layout, or its data fail the checks.
    """
    _wec.write_hydro(_to_dict(ds), os.fspath(path), format, force)
