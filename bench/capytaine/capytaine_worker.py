"""Capytaine side of the benchmark (run inside the throwaway virtualenv by run.py).

Solves heave radiation and head-sea diffraction of the hemisphere mesh given as a WAMIT
.gdf file, at the given ka = omega^2 a / g (a = 1 m, g = 9.81, rho = 1000), and prints one
JSON object: timings (wall and process CPU of solve_all only: mesh loading, imports and
Green-function tabulation excluded) and A*, B*, |F_e| per frequency.
"""
import argparse
import json
import time

import numpy as np
import capytaine as cpt

p = argparse.ArgumentParser()
p.add_argument("--mesh", required=True)
p.add_argument("--n-theta", type=int, required=True, help="panels around (rotation order)")
p.add_argument("--ka", required=True, help="comma-separated ka")
p.add_argument("--symmetry", choices=["none", "rotation"], default="none")
p.add_argument("--lid", choices=["yes", "no"], default="yes")
p.add_argument("--method", choices=["indirect", "direct"], default="indirect")
a = p.parse_args()

g, rho, radius = 9.81, 1000.0, 1.0
ka = [float(x) for x in a.ka.split(",")]
omega = [np.sqrt(k * g / radius) for k in ka]

mesh = cpt.load_mesh(a.mesh, file_format="gdf")
if a.symmetry == "rotation":
    mesh = cpt.RotationSymmetricMesh(wedge=mesh.extract_wedge(a.n_theta), n=a.n_theta)
# Capytaine's own lid on the interior free surface (rotation-symmetric when the mesh is).
lid = mesh.generate_lid(z=0.0) if a.lid == "yes" else None
body = cpt.FloatingBody(mesh=mesh, lid_mesh=lid)
body.add_translation_dof(direction=(0, 0, 1), name="Heave")

solver = cpt.BEMSolver(method=a.method)
# Warm-up: the first call builds the Green-function tabulation (not counted).
solver.solve(cpt.RadiationProblem(body=body, omega=1.0, radiating_dof="Heave", rho=rho, g=g))

problems = [cpt.RadiationProblem(body=body, omega=w, radiating_dof="Heave", rho=rho, g=g) for w in omega]
problems += [cpt.DiffractionProblem(body=body, omega=w, wave_direction=0.0, rho=rho, g=g) for w in omega]
# Threads: set OMP_NUM_THREADS / NUMBA_NUM_THREADS in the environment (run.py does).
kw = {"progress_bar": False}
t0, c0 = time.perf_counter(), time.process_time()
results = solver.solve_all(problems, **kw)
wall, cpu = time.perf_counter() - t0, time.process_time() - c0

m = rho * 2.0 / 3.0 * np.pi * radius**3
out = {w: {} for w in omega}
for r in results:
    w = r.omega
    key = min(out, key=lambda x: abs(x - w))
    if hasattr(r, "added_mass"):
        out[key]["A*"] = float(r.added_mass["Heave"]) / m
        out[key]["B*"] = float(r.radiation_damping["Heave"]) / (m * w)
    else:
        f = r.forces["Heave"]
        out[key]["Fd"] = complex(f)
# Froude-Krylov force from capytaine's own airy-wave integration for the total excitation.
from capytaine.bem.airy_waves import froude_krylov_force
for pb in problems[len(omega):]:
    key = min(out, key=lambda x: abs(x - pb.omega))
    fk = complex(froude_krylov_force(pb)["Heave"])
    out[key]["|Fe|"] = abs(fk + out[key]["Fd"])
if any(not np.isfinite(out[w].get("A*", np.nan)) for w in omega):
    raise SystemExit("capytaine returned NaN (a skipped problem?)")
rows = [{"ka": k, "A*": out[w]["A*"], "B*": out[w]["B*"], "|Fe|": out[w]["|Fe|"]} for k, w in zip(ka, omega)]
print(json.dumps({
    "solver": f"capytaine {cpt.__version__}", "method": a.method, "symmetry": a.symmetry,
    "lid": a.lid, "n_panels": int(body.mesh.nb_faces), "n_frequencies": len(omega),
    "wall_s": wall, "cpu_s": cpu, "rows": rows,
}))
