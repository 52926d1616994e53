#!/usr/bin/env python3
"""wec bem against Capytaine 3 on whole meshes of non-axisymmetric bodies (issue 12): a box
barge in heave and an OSWEC-like flap in pitch, no symmetry, lids on, one run, same machine.
Standard library only; Capytaine goes into a throwaway virtualenv (as run.py).

    python3 bench/capytaine/whole.py [--venv DIR] [--wec PATH] [--threads 1]
                                     [--sizes 32,64] [--wec-only 136] [--json out.json]

Bodies (deep water, rho = 1000, g = 9.81, head seas beta = 0):
* barge: box 10 m (x) x 5 m (y) x 2 m draught, heave; `--panels P` along the length
  (1.1 P^2 panels: P = 32, 60, 136 give 1184, 3960, 20672);
* flap: plate 18 m wide (y), 1.8 m thick (x), 9 m draught, pitch about the bottom edge
  (0, 0, -9) (OSWEC-like, without sea bed); about 1.04 P^2 panels.

For each size both codes solve radiation of the DOF and diffraction at the same frequencies
on the same .gdf mesh (exported by `wec bem --export-mesh`); `wec bem` runs with
`--symmetry none` (the default route, dense; WEC_BEM_SOLVER=compressed in the environment
for the compressed one), Capytaine with its indirect and direct formulations. `--wec-base`
runs a second wec binary (a build before a change) on the same meshes in the same run;
`--mirror` runs wec on the same body with its two mirror planes (`--symmetry mirror-xy`,
the generated mesh, whose panels are those of the whole mesh). Sizes in `--wec-only` run `wec` only (the dense
memory Capytaine would need, two complex N x N matrices, is printed). Timings: Capytaine's
`solve_all` (warm-up excluded); wec's solver time without the one-off Green-function tables
(`timing.total_s - timing.green_tables_s`, which includes its A(inf) solve), per frequency;
CPU time is the process's user + system time (from /usr/bin/time -v, which also gives the
peak resident memory of wec). Accuracy: each code's relative difference from the finest
`wec` result of the same body (A and B at each frequency; the largest). |F_e| is recorded
in the JSON but not compared: Capytaine's FK + diffraction sum in this worker disagrees
with wec's excitation at low frequency while A and B agree (not investigated).
"""
import argparse
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent
sys.path.insert(0, str(HERE))
from run import make_venv, sh  # noqa: E402

G, RHO = 9.81, 1000.0
BODIES = {
    "barge": {"gen": ["--body", "box", "--length", "10", "--width", "5", "--draft", "2"],
              "dof": "heave", "centre": "0,0,0", "omega": [0.6, 1.2, 2.0]},
    "flap": {"gen": ["--body", "plate", "--width", "18", "--thickness", "1.8", "--draft", "9"],
             "dof": "pitch", "centre": "0,0,-9", "omega": [0.6, 1.0, 1.6]},
}


def timed_v(cmd, env):
    """Run under /usr/bin/time -v when available: stdout, wall, CPU (user + sys), peak RSS [kB]."""
    tv = shutil.which("time") or "/usr/bin/time"
    use_tv = Path(tv).exists()
    full = [tv, "-v"] + cmd if use_tv else cmd
    t0 = time.perf_counter()
    r = subprocess.run(full, capture_output=True, text=True, env=env)
    wall = time.perf_counter() - t0
    if r.returncode != 0:
        sys.exit(f"command failed: {' '.join(map(str, cmd))}\n{r.stderr[-3000:]}")
    cpu, rss = float("nan"), None
    if use_tv:
        u = re.search(r"User time \(seconds\): ([\d.]+)", r.stderr)
        s = re.search(r"System time \(seconds\): ([\d.]+)", r.stderr)
        m = re.search(r"Maximum resident set size \(kbytes\): (\d+)", r.stderr)
        if u and s:
            cpu = float(u.group(1)) + float(s.group(1))
        if m:
            rss = int(m.group(1))
    return r.stdout, wall, cpu, rss


def main():
    p = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--venv", help="reuse (or create) this virtualenv")
    p.add_argument("--wec", help="path of the wec binary (default: cargo build --release -p wec-cli)")
    p.add_argument("--bodies", default="barge,flap")
    p.add_argument("--sizes", default="32,60", help="--panels values run by both codes")
    p.add_argument("--wec-only", default="136", help="--panels values run by wec only")
    p.add_argument("--threads", type=int, default=1, help="threads for both codes (0: defaults)")
    p.add_argument("--methods", default="indirect,direct")
    p.add_argument("--wec-base", help="a second wec binary (e.g. the build before a change), run on "
                   "the same meshes in the same run: rows 'wec bem (base)'")
    p.add_argument("--mirror", action="store_true",
                   help="also run wec on the same body with its two mirror planes "
                        "(--symmetry mirror-xy, generated mesh): rows 'wec bem (mirror-xy)'")
    p.add_argument("--json", help="write all results to this file")
    a = p.parse_args()

    tmp = tempfile.TemporaryDirectory(prefix="wec-capytaine-whole-")
    venv = Path(a.venv) if a.venv else Path(tmp.name) / "venv"
    py = make_venv(venv)
    if a.wec:
        wec = a.wec
    else:
        sh(["cargo", "build", "--release", "-q", "-p", "wec-cli"])
        wec = str(Path(os.environ.get("CARGO_TARGET_DIR", str(ROOT / "target"))) / "release" / "wec")
    env = dict(os.environ)
    if a.threads > 0:
        env.update(RAYON_NUM_THREADS=str(a.threads), OMP_NUM_THREADS=str(a.threads),
                   NUMBA_NUM_THREADS=str(a.threads), OPENBLAS_NUM_THREADS=str(a.threads),
                   MKL_NUM_THREADS=str(a.threads))
    both = [int(x) for x in a.sizes.split(",") if x]
    only = [int(x) for x in a.wec_only.split(",") if x]
    results = []
    for name in a.bodies.split(","):
        b = BODIES[name]
        om = ",".join(f"{w:.12g}" for w in b["omega"])
        for n in sorted(both + only):
            gdf = Path(tmp.name) / f"{name}_{n}.gdf"
            sh([wec, "bem"] + b["gen"] + ["--panels", str(n), "--symmetry", "none",
                                         "--export-mesh", str(gdf), "--json"])
            rows = []
            if n in both:
                for method in a.methods.split(","):
                    cmd = [str(py), str(HERE / "capytaine_whole.py"), "--mesh", str(gdf), "--omega", om,
                           "--dof", b["dof"], "--centre", b["centre"], "--method", method]
                    out, wall, cpu, rss = timed_v(cmd, env)
                    r = json.loads(out.strip().splitlines()[-1])
                    r["peak_rss_kb"] = rss
                    rows.append(r)
            def run_wec(binary, label, mesh_args):
                wcmd = [binary, "bem"] + mesh_args + ["--dofs", b["dof"],
                        "--rotation-centre", b["centre"], "--omega", om, "--density", str(RHO),
                        "--gravity", str(G), "--heading", "0", "--json"]
                out, wall, cpu, rss = timed_v(wcmd, env)
                v = json.loads(out)
                t = v["timing"]
                solver_s = t["total_s"] - t["green_tables_s"]
                return {"solver": label, "n_panels": v["n_panels"], "n_frequencies": len(v["omega"]),
                        "wall_s": solver_s, "cpu_s": cpu * solver_s / max(wall, 1e-9),
                        "per_frequency_s": t["per_frequency_s"], "process_wall_s": wall,
                        "process_cpu_s": cpu, "peak_rss_kb": rss, "timing": t,
                        "rows": [{"omega": om_i, "A": v["added_mass"][i][0][0],
                                  "B": v["radiation_damping"][i][0][0],
                                  "|Fe|": abs(complex(v["excitation_re"][i][0], v["excitation_im"][i][0]))}
                                 for i, om_i in enumerate(v["omega"])]}

            whole = ["--mesh", str(gdf), "--symmetry", "none"]
            if a.wec_base:
                rows.append(run_wec(a.wec_base, "wec bem (base)", whole))
            if a.mirror:
                rows.append(run_wec(wec, "wec bem (mirror-xy)",
                                    b["gen"] + ["--panels", str(n), "--symmetry", "mirror-xy"]))
            rows.append(run_wec(wec, "wec bem", whole))
            for r in rows:
                r["body"], r["panels_arg"] = name, n
            results.append(rows)
            if a.json:  # partial results after every size
                Path(a.json).write_text(json.dumps(results, indent=1))
            print(f"{name} P = {n}: " + ", ".join(f"{r['solver']} {r.get('method', '')} {r['wall_s']:.2f} s"
                                                 for r in rows), file=sys.stderr)

    # Reference: the finest wec result per body.
    ref = {}
    for rows in results:
        w = rows[-1]
        if w["body"] not in ref or w["n_panels"] > ref[w["body"]]["n_panels"]:
            ref[w["body"]] = w

    def err(r):
        f = ref[r["body"]]
        if f is r:
            return None
        e = 0.0
        for x, y in zip(r["rows"], f["rows"]):
            for k in ("A", "B"):
                e = max(e, abs(x[k] / y[k] - 1) * 100)
        return e

    print(f"\nthreads: {a.threads if a.threads > 0 else 'default'}; radiation + head-sea diffraction, "
          "lids on, no symmetry\n")
    print("| body | panels | code | s/freq (wall) | s/freq (CPU) | speed-up wall vs Capytaine indirect, direct "
          "| speed-up CPU | max diff from finest wec [%] | peak RSS [MB] |")
    print("|---|---:|---|---:|---:|---|---|---:|---:|")
    for rows in results:
        capy = [r for r in rows if "method" in r]
        base = [r for r in rows if r["solver"] == "wec bem (base)"]
        for r in rows:
            nf = r["n_frequencies"]
            sp = " / ".join(f"{c['wall_s'] / r['wall_s']:.1f}×" for c in capy)
            spc = " / ".join(f"{c['cpu_s'] / r['cpu_s']:.1f}×" for c in capy)
            e = err(r)
            name = r["solver"] + (f" ({r['method']})" if "method" in r else "")
            if base and r["solver"] == "wec bem":
                name += f" [CPU {base[0]['cpu_s'] / r['cpu_s']:.2f}× less than base]"
            rss = f"{r['peak_rss_kb'] / 1024:.0f}" if r.get("peak_rss_kb") else ""
            print(f"| {r['body']} | {r['n_panels']} | {name} | {r['wall_s'] / nf:.3f} | {r['cpu_s'] / nf:.3f} | "
                  f"{sp} | {spc} | {'reference' if e is None else f'{e:.3f}'} | {rss} |")
        if not capy:
            n = rows[-1]["n_panels"]
            print(f"|  | {n} | capytaine (not run) | | | | | | dense S and D: 2 x 16 N^2 = "
                  f"{2 * 16 * n * n / 2**30:.1f} GiB |")
    if a.json:
        Path(a.json).write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
