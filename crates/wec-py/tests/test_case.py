"""wec.Case, wec.freq, wec.time: the same model and the same numbers as the CLI.

The summary of ``Case.run`` is built by the library function that ``wec run --json`` prints
(wec_case::summary), so it must equal the CLI's JSON exactly; ``wec.freq`` goes through the
case model that ``wec freq`` builds from its flags, which the CLI's tests prove bit-identical
to the case-file door. Physics: the hemisphere's optimum power in a regular wave is the
axisymmetric limit P_max = J λ/2π = ρ g³ A² / (4 ω³) (3.37 with Haskind), and a time-domain
linear run reproduces its frequency-domain power.
"""
import json
import math
import os
import pathlib
import subprocess

import numpy as np
import pytest

import wec

REPO = pathlib.Path(__file__).resolve().parents[3]
EXAMPLES = REPO / "examples"


@pytest.fixture(scope="module")
def wec_bin():
    path = os.environ.get("WEC_BIN") or str(REPO / "target" / "release" / "wec")
    if not os.access(path, os.X_OK):
        pytest.fail(f"no wec binary at {path}: cargo build --release -p wec-cli, or set WEC_BIN")
    return path


def cli_json(wec_bin, *args):
    out = subprocess.run([wec_bin, *args, "--json"], capture_output=True, text=True, cwd=REPO)
    assert out.returncode == 0, out.stderr
    return json.loads(out.stdout)


@pytest.mark.parametrize("name", ["rm3-regular.toml", "rm3-irregular.toml", "ex33.toml"])
def test_case_file_summary_equals_wec_run_json(wec_bin, name, monkeypatch):
    monkeypatch.chdir(REPO)
    rel = f"examples/{name}"
    ours = wec.Case(rel).run().summary
    assert ours == cli_json(wec_bin, "run", rel)


def test_overrides_equal_wec_run_flags(wec_bin, monkeypatch):
    monkeypatch.chdir(REPO)
    rel = "examples/rm3-irregular.toml"
    ours = wec.Case(rel).run(coupling=False).summary
    assert ours == cli_json(wec_bin, "run", rel, "--coupling", "off")
    assert ours["coupling"] is False


def test_time_domain_case_equals_wec_run_and_has_series(wec_bin, monkeypatch):
    monkeypatch.chdir(REPO)
    rel = "examples/hemisphere-latching.toml"
    r = wec.Case(rel).run()
    assert r.summary == cli_json(wec_bin, "run", rel)
    s = r.series
    n = len(s["time"])
    assert s["position"].shape == (n, 1) and s["pto_power"].shape == (n,)
    assert np.all(np.diff(s["time"]) > 0)
    ds = r.to_xarray()
    assert ds.position.dims == ("time", "dof") and list(ds.dof.values) == ["heave"]
    # The summary's mean power is the mean of the recorded PTO power over its window
    # (trapezoid of the recorded samples, dt = 0.1 s, so to a fraction of a percent).
    td = r.summary["time_domain"]
    w = ds.sel(time=slice(td["averaging_start"], td["averaging_end"]))
    t, p = w.time.values, w.pto_power.values
    mean = np.sum(0.5 * (p[1:] + p[:-1]) * np.diff(t)) / (t[-1] - t[0])
    assert mean == pytest.approx(r.summary["ptos"]["latching"]["mean_power"], rel=5e-3)


def test_toml_string_and_dict_give_the_file_numbers():
    path = EXAMPLES / "rm3-regular.toml"
    text = path.read_text()
    a = wec.Case(path).run().summary
    b = wec.Case(text, base=EXAMPLES).run().summary
    import tomllib  # Python >= 3.11; the package itself needs none
    c = wec.Case(tomllib.loads(text), base=EXAMPLES).run().summary
    for s in (b, c):
        s.pop("case"), a.pop("case", None)
        assert s == a


def test_freq_equals_wec_freq(wec_bin):
    ours = wec.freq(radius=5, period=9, amplitude=1, damping=4e5)
    cli = cli_json(wec_bin, "freq", "--radius", "5", "--period", "9", "--amplitude", "1", "--damping", "4e5")
    assert ours.summary["ptos"]["pto"]["mean_power"] == cli["power"]
    assert ours.summary["bodies"]["body"]["heave_amplitude"] == cli["displacement_amplitude"]


def test_freq_optimal_control_equals_wec_freq_control_optimal(wec_bin):
    # Ex. 3.1 with a force and a stroke limit: both doors run the same case model (the case's
    # [control], wec_case::run), so the numbers are equal, not close.
    ours = wec.freq(radius=5, period=9, amplitude=1, control="optimal", max_force=2e5, max_stroke=0.8)
    cli = cli_json(wec_bin, "freq", "--radius", "5", "--period", "9", "--amplitude", "1",
                   "--control", "optimal", "--max-force", "2e5", "--max-stroke", "0.8")
    assert ours.summary["ptos"]["pto"]["mean_power"] == cli["power"]
    assert ours.summary["bodies"]["body"]["heave_amplitude"] == cli["displacement_amplitude"]
    c = ours.summary["control"]
    for k in ("objective_w", "force_max_n", "stroke_max_m", "iterations", "constraints_active"):
        assert c[k] == cli["control"][k], k
    # Both limits active (the optimum with 200 kN alone moves 0.98 m).
    assert c["constraints_active"]["force"] and c["constraints_active"]["stroke"]
    assert c["stroke_max_m"] == pytest.approx(0.8, rel=1e-6)
    with pytest.raises(ValueError, match="max_force"):
        wec.freq(radius=5, period=9, amplitude=1, control="optimal", max_force=-1.0)
    with pytest.raises(ValueError, match="control"):
        wec.freq(radius=5, period=9, amplitude=1, damping=4e5, max_force=2e5)


def test_freq_reactive_optimum_is_the_axisymmetric_limit():
    rho, g, a_w, t = 1025.0, 9.81, 1.0, 9.0
    w = 2 * math.pi / t
    r = wec.freq(radius=5, period=t, amplitude=a_w, density=rho, optimize="damping,stiffness")
    p_max = rho * g**3 * a_w**2 / (4 * w**3)
    # Hulme's tabulated coefficients are interpolated and the excitation follows from
    # Haskind's relation, so the identity holds to the interpolation's rounding.
    assert r.total_power == pytest.approx(p_max, rel=1e-9)


def test_time_linear_reproduces_the_frequency_domain_power():
    kw = dict(radius=5, period=9, amplitude=1, damping=4e5)
    fd = wec.freq(**kw).total_power
    td = wec.time(**kw, duration=400, dt=0.05, ramp=50)
    # Cummins with radiation memory against (3.29): the solver's own check is within
    # 0.5 % for a 0.05 s step once the transient has decayed (docs/validation.md).
    assert td.total_power == pytest.approx(fd, rel=5e-3)
    assert td.summary["time_domain"]["frequency_domain_power"] == pytest.approx(fd, rel=1e-12)


def test_freq_from_a_hydro_file_any_format():
    # The cylinder's Capytaine file, through read_hydro -> HydroData JSON -> the case model.
    nc = REPO / "data" / "bem-formats" / "capytaine" / "cylinder_hydrodynamics.nc"
    r = wec.freq(hydro=nc, period=8, amplitude=1, optimize="damping")
    assert r.total_power > 0
    assert r.summary["ptos"]["pto"]["damping"] > 0


def test_case_errors_name_the_key():
    with pytest.raises(ValueError, match="amplitude"):
        wec.freq(radius=5, period=9, damping=1e5)
    with pytest.raises(ValueError, match="damping"):
        wec.freq(radius=5, period=9, amplitude=1)
    with pytest.raises(ValueError, match="radius"):
        wec.freq(radius=-5, period=9, amplitude=1, damping=1e5)
    with pytest.raises(ValueError, match="unknown field|bogus"):
        wec.Case({"hydro": {"h": {"hemisphere": {"radius": 5}}}, "bogus": 1})
    with pytest.raises(ValueError, match="cannot read the case file"):
        wec.Case(REPO / "no-such-case.toml")
    with pytest.raises(ValueError, match="no time-domain settings"):
        wec.Case(EXAMPLES / "ex33.toml").run(domain="time")
    with pytest.raises(ValueError, match="domain = 'space'"):
        wec.Case(EXAMPLES / "ex33.toml").run(domain="space")
