#!/usr/bin/env python3
"""wec's optimal control against WecOptTool 3.3 on its first tutorial (WaveBot, regular wave,
750 N force limit). Standard library only; WecOptTool goes into a throwaway virtualenv.

    python3 bench/wecopttool/run.py [--venv DIR] [--out DIR] [--repeats 5] [--json FILE]

1. `wecopttool_worker.py` (in the venv): WaveBot mesh, Capytaine BEM at 0.3 ... 3.0 Hz,
   WecOptTool's `WEC.solve` (SLSQP, JAX gradients) `--repeats` times; writes the BEM dataset
   (Capytaine convention) and its results to OUT.
2. `cargo run --release -p wec-freq --example wavebot_control` on the same NetCDF file:
   the same 10 harmonics, the force limit at the same 80 points per period, then with
   collocation refinement (the limit holds between the points too).
   Part 2 of the tutorial too (drive train, generator, electrical power: `--electrical`).
3. Prints Markdown tables: mean power, largest force on a fine grid, wall and CPU time per
   solve, and the ratios.
"""
import argparse
import json
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent.parent


def sh(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"command failed: {' '.join(map(str, cmd))}\n{r.stderr[-4000:]}")
    return r.stdout


def make_venv(path):
    py = Path(path) / "bin" / "python"
    if not py.exists():
        print(f"creating virtualenv {path} (WecOptTool 3.3 with geometry extras) ...",
              file=sys.stderr)
        sh([sys.executable, "-m", "venv", str(path)])
        sh([str(py), "-m", "pip", "install", "--upgrade", "pip"])
        sh([str(py), "-m", "pip", "install", "wecopttool[geometry]==3.3.0"])
    return py


def median(v):
    v = sorted(v)
    return v[len(v) // 2]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--venv", default=str(HERE / "venv"))
    ap.add_argument("--out", default=str(HERE / "results"))
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--json")
    a = ap.parse_args()
    py = make_venv(a.venv)
    out = Path(a.out)
    sh([str(py), str(HERE / "wecopttool_worker.py"), str(out), "--repeats", str(a.repeats)])
    wot = json.loads((out / "wecopttool.json").read_text())
    sh(["cargo", "build", "--release", "-p", "wec-freq", "--example", "wavebot_control"])
    exe = ROOT / "target" / "release" / "examples" / "wavebot_control"
    nc = out / wot["bem_file"]
    ours = json.loads(sh([str(exe), str(nc), "--repeats", "50"]))
    ours_ref = json.loads(sh([str(exe), str(nc), "--repeats", "50", "--refine"]))
    ours_el = json.loads(sh([str(exe), str(nc), "--repeats", "50", "--electrical"]))
    runs = wot["runs"]
    w_wall = median([r["wall_s"] for r in runs])
    w_cpu = median([r["cpu_s"] for r in runs])
    p_w = runs[-1]["power_w"]
    rows = [
        ("WecOptTool 3.3 (SLSQP + JAX)", p_w, wot["force_max_n"], w_wall, w_cpu, runs[-1]["nit"]),
        ("wec (clarabel), 80 points", ours["power_w"], ours["force_max_n"],
         ours["mean_wall_s"], ours["mean_cpu_s"], ours["iterations"]),
        ("wec (clarabel), refined", ours_ref["power_w"], ours_ref["force_max_n"],
         ours_ref["mean_wall_s"], ours_ref["mean_cpu_s"], ours_ref["iterations"]),
    ]
    print("| solver | mean power [W] | vs WecOptTool | max force [N] | iterations | wall per "
          "solve [s] | CPU per solve [s] | CPU ratio |")
    print("|---|---|---|---|---|---|---|---|")
    for name, p, f, wall, cpu, it in rows:
        print(f"| {name} | {p:.6f} | {p / p_w - 1:+.2e} | {f:.2f} | {it} | {wall:.3e} | "
              f"{cpu:.3e} | {w_cpu / cpu:.0f}x |")
    el = wot["electrical"]["runs"]
    e_cpu = median([r["cpu_s"] for r in el])
    e_p = el[-1]["power_w"]
    print()
    print("| part 2 (electrical) | mean electrical power [W] | vs WecOptTool | wall per solve [s] | "
          "CPU per solve [s] | CPU ratio |")
    print("|---|---|---|---|---|---|")
    print(f"| WecOptTool 3.3 | {e_p:.6f} | — | {median([r['wall_s'] for r in el]):.3e} | "
          f"{e_cpu:.3e} | 1x |")
    print(f"| wec, 80 points | {ours_el['power_w']:.6f} | {ours_el['power_w'] / e_p - 1:+.2e} | "
          f"{ours_el['mean_wall_s']:.3e} | {ours_el['mean_cpu_s']:.3e} | "
          f"{e_cpu / ours_el['mean_cpu_s']:.0f}x |")
    if a.json:
        Path(a.json).write_text(json.dumps({"wecopttool": wot, "wec": ours,
                                            "wec_refined": ours_ref,
                                            "wec_electrical": ours_el}, indent=1))


if __name__ == "__main__":
    main()
