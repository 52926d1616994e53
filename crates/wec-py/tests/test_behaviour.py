"""Behaviour at the boundary: bad input through every function gives ValueError (or
TypeError for a wrong kind of argument) with the library's message, never a crash or a
panic (pyo3's PanicException is a BaseException, so `pytest.raises(ValueError)` would not
catch one); long calls release the GIL."""
import pathlib
import threading
import time as _time

import numpy as np
import pytest

import wec

REPO = pathlib.Path(__file__).resolve().parents[3]
CYL_NC = REPO / "data" / "bem-formats" / "capytaine" / "cylinder_hydrodynamics.nc"


def hemi():
    return wec.mesh.hemisphere(radius=5, panels=16)


BAD_CALLS = [
    ("read_hydro missing", lambda tmp: wec.read_hydro(tmp / "none.nc"), "none.nc"),
    ("read_hydro garbage", lambda tmp: (tmp.joinpath("g.nc").write_bytes(b"CDF\x02" + b"\xff" * 64),
                                        wec.read_hydro(tmp / "g.nc")), "g.nc"),
    ("read_hydro device", lambda tmp: wec.read_hydro("/dev/zero"), "zero"),
    ("write_hydro bad ext", lambda tmp: wec.write_hydro(wec.read_hydro(CYL_NC), tmp / "x.xyz"), "output format"),
    ("write_hydro nan", lambda tmp: wec.write_hydro(wec.read_hydro(CYL_NC).assign(
        added_mass=lambda d: d.added_mass * np.nan), tmp / "x.nc"), "no frequencies"),
    ("write_hydro rho", lambda tmp: wec.write_hydro(wec.read_hydro(CYL_NC).assign_coords(rho=-1.0), tmp / "x.nc"), "rho"),
    ("write_hydro dof name", lambda tmp: wec.write_hydro(wec.read_hydro(CYL_NC).assign_coords(
        radiating_dof=["a", "b", "c", "d", "e", "f"], influenced_dof=["a", "b", "c", "d", "e", "f"]), tmp / "x.nc"), "DOF name"),
    ("mesh radius", lambda tmp: wec.mesh.hemisphere(radius=-1), "radius"),
    ("mesh nan", lambda tmp: wec.mesh.cylinder(radius=float("nan"), draft=1), "radius"),
    ("mesh panels", lambda tmp: wec.mesh.hemisphere(radius=1, panels=7), "panels"),
    ("mesh symmetry", lambda tmp: wec.mesh.box(1, 1, 1, symmetry="rotation"), "symmetry"),
    ("mesh file", lambda tmp: wec.mesh.from_file(tmp / "none.stl"), "none.stl"),
    ("mesh arrays index", lambda tmp: wec.mesh.from_arrays([[0, 0, -1], [1, 0, -1], [0, 1, -1]], [[0, 1, 5]]), "out of range"),
    ("mesh arrays shape", lambda tmp: wec.mesh.from_arrays([[0, 0], [1, 0]], [[0, 1, 1]]), "shape"),
    ("mesh arrays open", lambda tmp: wec.mesh.from_arrays([[0, 0, -1], [1, 0, -1], [0, 1, -1]], [[0, 1, 2]]), ""),
    ("bem omega", lambda tmp: wec.bem(hemi(), [-1.0]), "omega"),
    ("bem omega nan", lambda tmp: wec.bem(hemi(), [float("nan")]), "omega"),
    ("bem period", lambda tmp: wec.bem(hemi(), period=[0.0]), "period"),
    ("bem dofs", lambda tmp: wec.bem(hemi(), [1.0], dofs=["twist"]), "twist"),
    ("bem depth", lambda tmp: wec.bem(hemi(), [1.0], depth=-3), "depth"),
    ("bem shallow", lambda tmp: wec.bem(hemi(), [1.0], depth=1.0), ""),
    ("bem density", lambda tmp: wec.bem(hemi(), [1.0], density=0), "density"),
    ("bem heading", lambda tmp: wec.bem(hemi(), [1.0], wave_direction=float("inf")), "wave_direction"),
    ("case text", lambda tmp: wec.Case("title = 3\n"), "<string>:1: invalid type"),
    ("case dict type", lambda tmp: wec.Case({"waves": {"kind": "regular", "period": "nine"}}), "expected f64"),
    ("case missing file", lambda tmp: wec.Case(tmp / "none.toml"), "none.toml"),
    ("case incomplete", lambda tmp: wec.Case({"hydro": {"h": {"json": str(tmp / "none.json")}}}), "no [waves] table"),
    ("freq period", lambda tmp: wec.freq(radius=5, period=-9, amplitude=1, damping=1), "period"),
    ("freq outside data", lambda tmp: wec.freq(hydro=CYL_NC, period=1000, amplitude=1, damping=1), "outside"),
    ("freq spectrum", lambda tmp: wec.freq(radius=5, spectrum="weird", hs=1, te=9, damping=1), "spectrum"),
    ("time dt", lambda tmp: wec.time(radius=5, period=9, amplitude=1, damping=1, dt=-0.1), "dt"),
    ("time pto key", lambda tmp: wec.time(radius=5, period=9, amplitude=1, damping=1, bogus_key=3), "bogus_key"),
    ("time coulomb force", lambda tmp: wec.time(radius=5, period=9, amplitude=1, pto="coulomb", force=-1), "force"),
]


@pytest.mark.parametrize("name,call,needle", BAD_CALLS, ids=[c[0] for c in BAD_CALLS])
def test_bad_input_is_a_value_error_naming_it(tmp_path, name, call, needle):
    with pytest.raises(ValueError) as e:
        call(tmp_path)
    assert needle in str(e.value), str(e.value)
    assert "internal error" not in str(e.value)


def test_wrong_argument_kinds_are_type_errors():
    with pytest.raises(TypeError):
        wec.bem(3.5, [1.0])
    with pytest.raises(TypeError):
        wec.Case(42)


def test_long_calls_release_the_gil():
    """A Python thread keeps running while a time-domain run computes in Rust."""
    ticks = []
    stop = threading.Event()

    def tick():
        while not stop.is_set():
            ticks.append(_time.perf_counter())
            _time.sleep(0.005)

    t = threading.Thread(target=tick)
    t.start()
    t0 = _time.perf_counter()
    wec.time(radius=5, spectrum="pm", hs=2, te=9, damping=4e5, duration=7200)
    t1 = _time.perf_counter()
    stop.set()
    t.join()
    during = [x for x in ticks if t0 < x < t1]
    # A thread blocked on the GIL for the whole run would tick at most a couple of times;
    # free, it ticks every ~5 ms of the run (the 2-hour run takes ~0.2 s here).
    assert len(during) >= min(5, 0.2 * (t1 - t0) / 0.005), (t1 - t0, len(during))


def test_ctrl_c_interrupts_a_long_run():
    """SIGINT during a run raises KeyboardInterrupt at once: the calling thread waits with the
    GIL released and checks for signals every 50 ms (the run itself, 20 h of simulated time,
    takes ~0.9 s here; it finishes in the background and is dropped)."""
    import os
    import signal

    timer = threading.Timer(0.15, lambda: os.kill(os.getpid(), signal.SIGINT))
    t0 = _time.perf_counter()
    timer.start()
    with pytest.raises(KeyboardInterrupt):
        wec.time(radius=5, spectrum="pm", hs=2, te=9, damping=4e5, duration=72000, record_every=50)
    elapsed = _time.perf_counter() - t0
    timer.join()
    # Interrupted within a few polling periods of the signal, well before the run's end.
    assert elapsed < 0.15 + 0.3, elapsed
