"""Cases: :class:`Case` (the one validated model of a run), :class:`Result`, and the
one-body conveniences :func:`freq` and :func:`time` that mirror ``wec freq`` / ``wec time``."""
from __future__ import annotations

import json
import os
import pathlib
import tempfile
from typing import Any, Callable, Dict, Mapping, Optional, Sequence, Union

import numpy as np

from . import _wec
from ._progress import optimisation_bar

PathLike = Union[str, "os.PathLike[str]"]


class Result:
    """The outcome of :meth:`Case.run`.

    Attributes
    ----------
    summary : dict
        Exactly the JSON object of ``wec run --json`` for the same case (built by the same
        library function): ``bodies``, ``ptos``, ``total_power`` [W], ``analysis``,
        ``waves``, ``time``, ``hydro``, ``time_domain`` for a time-domain run, and
        ``warnings`` when there are any.
    text : str
        The text report of ``wec run``.
    warnings : list of str
        Warnings of the run (the CLI prints them on stderr).
    series : dict of numpy.ndarray or None
        Time domain only: ``time`` (nt,) [s]; ``position``, ``velocity``,
        ``acceleration``, ``excitation``, ``radiation_memory``, ``pto_force`` (nt, ndof)
        [m, m/s, m/s^2, N; rad and N m for rotations]; ``pto_power``, ``absorbed_power``
        (nt,) [W]; ``held`` (nt,) bool; ``pto_states``, ``pto_outputs`` (nt, k) with
        ``pto_state_names``, ``pto_output_names``; ``dof_labels``.
    """

    def __init__(self, raw: Dict[str, Any]):
        self.summary: Dict[str, Any] = json.loads(raw["summary"])
        self.text: str = raw["text"]
        self.warnings = list(raw["warnings"])
        if self.warnings:  # as `wec --json` adds them
            self.summary["warnings"] = list(self.warnings)
        self.series: Optional[Dict[str, Any]] = raw["series"]

    @property
    def total_power(self) -> float:
        """Total mean PTO power [W] (``summary["total_power"]``)."""
        return float(self.summary["total_power"])

    def to_xarray(self):
        """The time series as an ``xarray.Dataset`` (dims ``time``, ``dof``; PTO states and
        outputs on ``pto_state`` and ``pto_output``).

        Raises
        ------
        ValueError
            The run was in the frequency domain (no time series).
        """
        if self.series is None:
            raise ValueError("a frequency-domain run has no time series")
        import xarray as xr

        s = self.series
        td = ("time", "dof")
        ds = xr.Dataset(
            {
                "position": (td, s["position"]),
                "velocity": (td, s["velocity"]),
                "acceleration": (td, s["acceleration"]),
                "excitation": (td, s["excitation"]),
                "radiation_memory": (td, s["radiation_memory"]),
                "pto_force": (td, s["pto_force"]),
                "pto_power": ("time", s["pto_power"], {"units": "W"}),
                "absorbed_power": ("time", s["absorbed_power"], {"units": "W"}),
                "held": ("time", s["held"]),
                "pto_states": (("time", "pto_state"), s["pto_states"]),
                "pto_outputs": (("time", "pto_output"), s["pto_outputs"]),
            },
            coords={
                "time": ("time", s["time"], {"units": "s"}),
                "dof": ("dof", np.array(s["dof_labels"], dtype=object)),
                "rotational": ("dof", np.array(s["rotational"], dtype=bool)),
                "pto_state": ("pto_state", np.array(s["pto_state_names"], dtype=object)),
                "pto_output": ("pto_output", np.array(s["pto_output_names"], dtype=object)),
            },
        )
        ds.attrs["total_power"] = self.total_power
        return ds

    def __repr__(self) -> str:
        return f"<wec.Result {self.summary.get('analysis')} domain, total_power={self.total_power:.6g} W>"


class Case:
    """A validated case: bodies, hydrodynamics, PTOs, moorings, waves and the analysis.

    The same model as ``wec run CASE.toml`` (schema: ``docs/case-file.md``), checked by the
    same strict parser, so errors name the key, the value and the allowed range.

    Parameters
    ----------
    source : str, os.PathLike or dict
        A case file path; TOML text (a string with a newline or ``=``); or a dict in the
        case-file schema (``{"hydro": {...}, "body": [...], "pto": [...], "waves": {...},
        "analysis": {...}}``).
    base : str or os.PathLike, optional
        Directory that relative paths inside TOML text or a dict are relative to (default:
        the current directory). A case file's paths are relative to the file.

    Raises
    ------
    ValueError
        The case is invalid (message as ``wec run`` prints it).

    Examples
    --------
    >>> case = wec.Case("examples/rm3-regular.toml")            # doctest: +SKIP
    >>> case.run().summary["total_power"]                        # doctest: +SKIP
    """

    def __init__(self, source: Union[PathLike, Mapping[str, Any]], *, base: Optional[PathLike] = None):
        # What rebuilds this case in another process (pickling for Dask workers).
        self._source: Any = None
        self._overrides: Dict[str, Any] = {}
        if isinstance(source, _wec.Case):
            self._case = source
            return
        base_dir = os.path.abspath(os.fspath(base)) if base is not None else os.getcwd()
        if isinstance(source, Mapping):
            text = json.dumps(_plain(source))
            self._case = _wec.Case.from_json(text, base_dir)
            self._source = ("json", text, base_dir)
        elif isinstance(source, os.PathLike) or (isinstance(source, str) and "\n" not in source and "=" not in source):
            path = os.path.abspath(os.fspath(source))
            self._case = _wec.Case.from_file(os.fspath(source))
            self._source = ("file", path, None)
        elif isinstance(source, str):
            self._case = _wec.Case.from_toml(source, base_dir)
            self._source = ("toml", source, base_dir)
        else:
            raise TypeError(f"Case(source): expected a path, TOML text or a dict, not {type(source).__name__}")

    def __reduce__(self):
        if self._source is None:
            raise TypeError("this wec.Case cannot be pickled (it was not made from a file, TOML text or dict)")
        return (_rebuild, (self._source, self._overrides))

    @classmethod
    def from_file(cls, path: PathLike) -> "Case":
        """Load a case file."""
        return cls(_wec.Case.from_file(os.fspath(path)))

    @classmethod
    def from_toml(cls, text: str, *, base: Optional[PathLike] = None) -> "Case":
        """A case from TOML text (relative paths relative to ``base``, default the cwd)."""
        return cls(_wec.Case.from_toml(text, os.fspath(base) if base is not None else os.getcwd()))

    @classmethod
    def from_dict(cls, d: Mapping[str, Any], *, base: Optional[PathLike] = None) -> "Case":
        """A case from a dict in the case-file schema."""
        return cls(d, base=base)

    @property
    def title(self) -> Optional[str]:
        """The case's title."""
        return self._case.title

    @property
    def domain(self) -> str:
        """``"frequency"`` or ``"time"``."""
        return self._case.domain

    @property
    def dof_labels(self) -> list:
        """Labels of the active DOFs (``float_heave``, ...)."""
        return list(self._case.dof_labels)

    def with_overrides(self, *, coupling: Optional[bool] = None, domain: Optional[str] = None) -> "Case":
        """A copy with ``wec run``'s overrides ``--coupling on|off`` and ``--domain``.

        Parameters
        ----------
        coupling : bool, optional
            Keep (True) or drop (False) the body-to-body hydrodynamic coupling.
        domain : {"frequency", "time"}, optional
            Solve in this domain (``"time"`` needs the case's time settings).
        """
        c = Case(self._case.with_overrides(coupling, domain))
        c._source = self._source
        c._overrides = {**self._overrides, **{k: v for k, v in (("coupling", coupling), ("domain", domain)) if v is not None}}
        return c

    def run(self, *, coupling: Optional[bool] = None, domain: Optional[str] = None,
            progress: Union[bool, Callable[[int, float, float], None], None] = None) -> Result:
        """Run the case (frequency or time domain, as the case says).

        The Rust run releases the GIL; Ctrl-C interrupts the call.

        Parameters
        ----------
        coupling, domain
            As :meth:`with_overrides`.
        progress : bool or callable, optional
            For a hydraulic PTO with ``optimize = "control_g"``: ``True`` shows a ``tqdm``
            bar of the evaluations (when tqdm is installed), or a callable
            ``progress(evaluation, G [s/kg], mean power [W])``. Default: a bar when tqdm is
            installed and the optimisation runs.

        Returns
        -------
        Result
        """
        case = self if coupling is None and domain is None else self.with_overrides(coupling=coupling, domain=domain)
        with optimisation_bar(progress) as cb:
            raw = case._case.run(cb)
        return Result(raw)

    def __repr__(self) -> str:
        return f"<wec.Case {self.title or ''!s} ({self.domain} domain, DOFs {self.dof_labels})>"


def _rebuild(source, overrides) -> "Case":
    kind, x, base = source
    if kind == "file":
        c = Case(pathlib.Path(x))
    elif kind == "toml":
        c = Case.from_toml(x, base=base)
    else:
        c = Case(json.loads(x), base=base)
    return c.with_overrides(**overrides) if overrides else c


def _plain(x: Any) -> Any:
    """JSON-ready copy of a case dict: numpy scalars and arrays to Python numbers and lists,
    paths to strings."""
    if isinstance(x, Mapping):
        return {str(k): _plain(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_plain(v) for v in x]
    if isinstance(x, np.ndarray):
        return _plain(x.tolist())
    if isinstance(x, np.generic):
        return x.item()
    if isinstance(x, os.PathLike):
        return os.fspath(x)
    return x


def _waves(period, amplitude, spectrum, hs, te, tp, gamma, seed, omega_min, omega_max, components, heading):
    if spectrum is None:
        w: Dict[str, Any] = {"kind": "regular", "period": period, "amplitude": amplitude}
    else:
        w = {"kind": "irregular", "spectrum": {"bretschneider": "pm"}.get(spectrum, spectrum), "seed": seed}
        for k, v in (("hs", hs), ("te", te), ("tp", tp), ("omega_min", omega_min),
                     ("omega_max", omega_max), ("components", components)):
            if v is not None:
                w[k] = v
        if spectrum == "jonswap":
            w["gamma"] = gamma
    if heading:
        w["heading"] = heading
    return {k: v for k, v in w.items() if v is not None}


def _one_body(radius, hydro, mode, density, force_hydro, tmp: pathlib.Path):
    """The ``[hydro]`` and ``[[body]]`` of a one-body case: the analytic hemisphere of
    ``radius`` or any file ``wec`` reads (formats the case schema has no key for go through
    :func:`wec.read_hydro` into a HydroData JSON file, with the same import checks)."""
    if (radius is None) == (hydro is None):
        raise ValueError("give radius=R (hemisphere radius in m) or hydro=FILE, not both or neither")
    if radius is not None:
        src = {"hemisphere": {"radius": radius}, "density": density}
    else:
        path = pathlib.Path(hydro)
        if path.suffix.lower() != ".json":
            from ._hydro import read_hydro, write_hydro

            path = tmp / "hydro.json"
            write_hydro(read_hydro(hydro, force=force_hydro), path, force=force_hydro)
        src = {"json": str(path)}
    body = {"name": "body", "hydro": "h", "modes": [mode]}
    return {"h": src}, [body]


def _pto(kind, damping, stiffness, optimize, extra):
    p: Dict[str, Any] = {"name": "pto", "kind": kind, "body": "body", "stiffness": stiffness}
    if damping is not None:
        p["damping"] = damping
    if optimize is not None:
        p["optimize"] = ",".join(optimize) if isinstance(optimize, (list, tuple)) else optimize
    p.update(extra)
    return p


def freq(*, radius: Optional[float] = None, hydro: Optional[PathLike] = None, mode: str = "heave",
         density: float = 1025.0, force_hydro: bool = False,
         period: Optional[float] = None, amplitude: Optional[float] = None,
         spectrum: Optional[str] = None, hs: Optional[float] = None, te: Optional[float] = None,
         tp: Optional[float] = None, gamma: float = 3.3, seed: int = 1,
         omega_min: Optional[float] = None, omega_max: Optional[float] = None,
         components: Optional[int] = None, heading: float = 0.0,
         damping: Optional[float] = None, stiffness: float = 0.0,
         optimize: Union[str, Sequence[str], None] = None,
         control: Optional[str] = None, max_force: Optional[float] = None,
         max_stroke: Optional[float] = None, max_velocity: Optional[float] = None,
         max_power: Optional[float] = None, harmonics: Optional[int] = None) -> Result:
    """One body in the frequency domain, as ``wec freq`` (through the same case model).

    Parameters
    ----------
    radius : float, optional
        Radius a [m] of the analytic hemisphere (Hulme's coefficients, MODEL.md §3).
    hydro : str or os.PathLike, optional
        Instead of ``radius``: any hydrodynamic data file ``wec`` reads.
    mode : str, default "heave"
        The mode of the body the PTO drives (with ``hydro``).
    density : float, default 1025
        Water density rho [kg/m^3] of the hemisphere.
    force_hydro : bool, default False
        Use ``hydro`` data the import checks call unusable.
    period, amplitude : float, optional
        Regular wave: period T [s] and amplitude A_w [m].
    spectrum : {"pm", "bretschneider", "jonswap"}, optional
        Irregular sea: Pierson-Moskowitz in (hs, te) (the chapter's) or (hs, tp);
        JONSWAP in (hs, tp, gamma).
    hs, te, tp, gamma : float, optional
        Significant height [m], energy period [s], peak period [s], peak enhancement.
    seed : int, default 1
        Seed of the random phases.
    omega_min, omega_max, components : optional
        Component band [rad/s] and count (default: the chapter's 225 components).
    heading : float, default 0
        Wave heading [deg].
    damping, stiffness : float
        Linear PTO C [N s/m] and K [N/m].
    optimize : {"damping", "damping,stiffness"}, optional
        Optimal C (K fixed), or the reactive optimum (regular waves).
    control : {"optimal"}, optional
        The PTO force that maximises the mean power under the limits (pseudo-spectral
        optimal control, as ``wec freq --control optimal``; the case's ``[control]``), instead
        of a linear law: give no ``damping``, ``stiffness`` or ``optimize``.
    max_force, max_stroke, max_velocity, max_power : float, optional
        Limits of the optimal control: |force| [N], |stroke| [m], |velocity| [m/s],
        |instantaneous power| [W].
    harmonics : int, optional
        Harmonics of the optimal control (default 10 for a regular wave).

    Returns
    -------
    Result
        ``summary`` as ``wec run --json``; PTO ``"pto"``, body ``"body"``; with ``control``,
        ``summary["control"]`` as ``wec freq --control optimal --json``'s ``control``.
    """
    return _single("frequency", locals(), {})


def time(*, radius: Optional[float] = None, hydro: Optional[PathLike] = None, mode: str = "heave",
         density: float = 1025.0, force_hydro: bool = False,
         period: Optional[float] = None, amplitude: Optional[float] = None,
         spectrum: Optional[str] = None, hs: Optional[float] = None, te: Optional[float] = None,
         tp: Optional[float] = None, gamma: float = 3.3, seed: int = 1,
         omega_min: Optional[float] = None, omega_max: Optional[float] = None,
         components: Optional[int] = None, heading: float = 0.0,
         damping: Optional[float] = None, stiffness: float = 0.0,
         optimize: Union[str, Sequence[str], None] = None,
         duration: float = 600.0, dt: float = 0.1, ramp: float = 0.0,
         radiation: str = "convolution", memory: Optional[float] = None,
         average_from: Optional[float] = None, record_every: int = 1,
         pto: str = "linear", progress=None, **pto_keys: Any) -> Result:
    """One body in the time domain (Cummins, radiation memory), as ``wec time``.

    Parameters
    ----------
    radius, hydro, mode, density, force_hydro, period, amplitude, spectrum, hs, te, tp, gamma, seed, omega_min, omega_max, components, heading, damping, stiffness, optimize
        As :func:`freq`.
    duration : float, default 600
        Simulated time [s].
    dt : float, default 0.1
        Time step [s].
    ramp : float, default 0
        Excitation ramp-in [s].
    radiation : {"convolution", "state-space"}
        Radiation force model.
    memory : float, optional
        Convolution window [s].
    average_from : float, optional
        Earliest start of the averaging window [s].
    record_every : int, default 1
        Record every k-th step.
    pto : {"linear", "coulomb", "latching", "hydraulic"}
        PTO kind; its keys (``force``, ``latching_r``, ``ram_area``, ``gas_mass_hp``,
        ``gas_mass_lp``, ``gas_volume``, ``control_g``, ...; ``docs/case-file.md``) as
        further keyword arguments.
    progress : bool or callable, optional
        As :meth:`Case.run`.

    Returns
    -------
    Result
        With the time series (``series``, :meth:`Result.to_xarray`).
    """
    a = dict(locals())
    keys = a.pop("pto_keys")
    return _single("time", a, keys)


def _single(domain: str, a: Dict[str, Any], pto_keys: Dict[str, Any]) -> Result:
    with tempfile.TemporaryDirectory(prefix="wec-") as tmp:
        hydro, bodies = _one_body(a["radius"], a["hydro"], a["mode"], a["density"], a["force_hydro"],
                                  pathlib.Path(tmp))
        case: Dict[str, Any] = {
            "hydro": hydro,
            "body": bodies,
            "pto": [_pto(a.get("pto", "linear"), a["damping"], a["stiffness"], a["optimize"], pto_keys)],
            "waves": _waves(a["period"], a["amplitude"], a["spectrum"], a["hs"], a["te"], a["tp"], a["gamma"],
                            a["seed"], a["omega_min"], a["omega_max"], a["components"], a["heading"]),
            "analysis": {"domain": domain},
        }
        if a.get("control") is not None:
            ctl: Dict[str, Any] = {"kind": a["control"]}
            for k in ("max_force", "max_stroke", "max_velocity", "max_power", "harmonics"):
                if a.get(k) is not None:
                    ctl[k] = a[k]
            case["control"] = ctl
        elif any(a.get(k) is not None for k in ("max_force", "max_stroke", "max_velocity", "max_power",
                                                "harmonics")):
            raise ValueError("max_force, max_stroke, max_velocity, max_power and harmonics need control=\"optimal\"")
        if domain == "time":
            an = case["analysis"]
            an.update({"duration": a["duration"], "dt": a["dt"], "ramp": a["ramp"],
                       "radiation": a["radiation"], "record_every": a["record_every"]})
            for k in ("memory", "average_from"):
                if a[k] is not None:
                    an[k] = a[k]
        return Case(case).run(progress=a.get("progress"))
