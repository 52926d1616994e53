"""Runs inside the throwaway venv (see README.md): WecOptTool 3.3's first tutorial, part 1.

WaveBot (wecopttool.geom.WaveBot, mesh_size_factor 0.5), heave only, Capytaine BEM at
f = 0.3 ... 3.0 Hz (10 harmonics of f1 = 0.3 Hz, no zero frequency), regular wave 0.3 Hz,
amplitude 0.0625 m, phase 30 deg, unstructured PTO force limited to 750 N at 4x the
collocation points, mean mechanical power. Writes the BEM dataset in Capytaine's own
convention (exp(-i w t), what `wec`'s NetCDF reader expects) and a JSON of WecOptTool's
results and timings.

Usage: python wecopttool_worker.py OUT_DIR [--repeats N]
"""

import argparse
import copy
import json
import logging
import time
from pathlib import Path

import numpy as np
import jax.numpy as jnp
import capytaine as cpy
import wecopttool as wot


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out", type=Path)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--fmax", type=float, default=750.0)
    args = ap.parse_args()
    args.out.mkdir(parents=True, exist_ok=True)
    logging.getLogger().setLevel(logging.WARNING)

    wavefreq = 0.3
    f1 = wavefreq
    nfreq = 10
    freq = wot.frequency(f1, nfreq, False)
    amplitude, phase, wavedir = 0.0625, 30.0, 0.0
    waves = wot.waves.regular_wave(f1, nfreq, wavefreq, amplitude, phase, wavedir)

    wb = wot.geom.WaveBot()
    mesh = wb.mesh(0.5)
    fb = cpy.FloatingBody.from_meshio(mesh, name="WaveBot")
    fb.add_translation_dof(name="Heave")
    ndof = fb.nb_dofs
    t0 = time.perf_counter()
    bem_data = wot.run_bem(fb, freq)
    t_bem = time.perf_counter() - t0

    # Back to Capytaine's convention for the file (run_bem conjugated the excitation).
    raw = wot.change_bem_convention(copy.deepcopy(bem_data))
    nc = args.out / "wavebot_bem.nc"
    if nc.exists():
        nc.unlink()
    # xarray cannot encode Capytaine's categorical DOF coordinates: make them plain strings.
    for c in list(raw.coords):
        if str(raw[c].dtype) == "category" or "Categorical" in repr(raw[c].dtype):
            raw = raw.assign_coords({c: np.asarray(raw[c].values).astype(str)})
    wot.write_netcdf(str(nc), raw)

    pto = wot.pto.PTO(ndof, np.eye(ndof), None, None, None, ["PTO_Heave"])
    f_max = args.fmax
    nsubsteps = 4

    def const_f_pto(wec, x_wec, x_opt, waves):
        f = pto.force_on_wec(wec, x_wec, x_opt, waves, nsubsteps)
        return f_max - jnp.abs(f.flatten())

    wec = wot.WEC.from_bem(
        bem_data,
        constraints=[{"type": "ineq", "fun": const_f_pto}],
        friction=None,
        f_add={"PTO": pto.force_on_wec},
    )
    nstate_opt = 2 * nfreq
    runs = []
    res = None
    for _ in range(args.repeats):
        t0 = time.perf_counter()
        c0 = time.process_time()
        res = wec.solve(
            waves,
            pto.mechanical_average_power,
            nstate_opt,
            optim_options={"maxiter": 200, "disp": False},
            scale_x_wec=1e1,
            scale_x_opt=1e-3,
            scale_obj=1e-2,
        )
        runs.append(
            {
                "wall_s": time.perf_counter() - t0,
                "cpu_s": time.process_time() - c0,
                "power_w": float(res[0].fun),
                "nit": int(res[0].nit),
                "status": int(res[0].status),
                "message": str(res[0].message),
            }
        )
    print(json.dumps(runs), flush=True)
    pto_fdom, pto_tdom = pto.post_process(wec, res, waves, nsubsteps=8)
    wec_fdom, wec_tdom = wec.post_process(wec, res, waves, nsubsteps=8)
    first = lambda d: d[0] if isinstance(d, (list, tuple)) else d
    force = np.asarray(first(pto_tdom)["force"].values).ravel()
    pos = np.asarray(first(wec_tdom)["pos"].values).ravel()
    out = {
        "wecopttool": wot.__version__ if hasattr(wot, "__version__") else "3.3.0",
        "capytaine": cpy.__version__,
        "bem_s": t_bem,
        "bem_file": nc.name,
        "f1_hz": f1,
        "nfreq": nfreq,
        "amplitude_m": amplitude,
        "phase_deg": phase,
        "f_max_n": f_max,
        "nsubsteps": nsubsteps,
        "runs": runs,
        "force_max_n": float(np.max(np.abs(force))),
        "pos_max_m": float(np.max(np.abs(pos))),
    }
    # Part 2: electrical power with the tutorial's drive train and generator (2-port
    # impedance), the same 750 N limit on the force on the WEC.
    omega = bem_data.omega.values
    gear_ratio, torque_constant = 12.0, 6.7
    winding_resistance, winding_inductance = 0.5, 0.0
    drivetrain_inertia, drivetrain_friction, drivetrain_stiffness = 2.0, 1.0, 0.0
    z_dt = (1j * omega * drivetrain_inertia + drivetrain_friction
            + 1 / (1j * omega) * drivetrain_stiffness)
    z_w = winding_resistance + 1j * omega * winding_inductance
    off = np.sqrt(3.0 / 2.0) * torque_constant * gear_ratio
    imp = np.array([[-(gear_ratio ** 2) * z_dt, -(off + 0j) * np.ones(omega.shape)],
                    [-(off + 0j) * np.ones(omega.shape), z_w]])
    pto2 = wot.pto.PTO(ndof, np.eye(ndof), None, imp, None, ["PTO_Heave_Ex2"])

    def const_f_pto2(wec, x_wec, x_opt, waves):
        f = pto2.force_on_wec(wec, x_wec, x_opt, waves, nsubsteps)
        return f_max - jnp.abs(f.flatten())

    wec2 = wot.WEC.from_bem(
        bem_data,
        constraints=[{"type": "ineq", "fun": const_f_pto2}],
        friction=None,
        f_add={"PTO": pto2.force_on_wec},
    )
    runs2 = []
    for _ in range(max(1, args.repeats // 2)):
        t0 = time.perf_counter()
        c0 = time.process_time()
        res2 = wec2.solve(waves, pto2.average_power, nstate_opt,
                          optim_options={"maxiter": 200, "disp": False},
                          scale_x_wec=1e1, scale_x_opt=1e-3, scale_obj=1e-2)
        runs2.append({"wall_s": time.perf_counter() - t0,
                      "cpu_s": time.process_time() - c0,
                      "power_w": float(res2[0].fun), "nit": int(res2[0].nit),
                      "status": int(res2[0].status)})
    out["electrical"] = {"gear_ratio": gear_ratio, "torque_constant": torque_constant,
                         "park_factor": float(np.sqrt(1.5)),
                         "winding_resistance": winding_resistance,
                         "drivetrain_inertia": drivetrain_inertia,
                         "drivetrain_friction": drivetrain_friction, "runs": runs2}
    (args.out / "wecopttool.json").write_text(json.dumps(out, indent=1))
    print(json.dumps(out, indent=1))


if __name__ == "__main__":
    main()
