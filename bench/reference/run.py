#!/usr/bin/env python3
"""`wec` against an independent simple reference integrator (issue 12 item 4).

Standard library only. Steps: build `wec` and the `reference_inputs` example, which runs the
§3.7.5 hydraulic case (Θ iteration at dt = 0.1 s, then that charge held fixed at dt = 0.1,
0.05, 0.025 s) and writes the constants, memory functions and excitation series; run
`worker.py` (Python + numba, in a throwaway venv) on the same inputs; then alternate the
whole processes (`wec time --pto hydraulic`, the README command, and the worker's single run)
and print a Markdown table of CPU times, ratios and the dt-convergence of both.

    python3 bench/reference/run.py                 # temporary venv, 5 repetitions
    python3 bench/reference/run.py --venv /tmp/ref # keep the venv between runs
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
README_CMD = ["time", "--radius", "5", "--spectrum", "pm", "--hs", "1.5", "--te", "11",
              "--duration", "7200", "--pto", "hydraulic", "--ram-area", "0.01767",
              "--gas-mass-hp", "150", "--gas-mass-lp", "30", "--gas-volume", "5.17",
              "--control-g", "0.6e-6", "--json"]


def child_cpu(cmd, **kw):
    """Run cmd; return (its stdout, user + system CPU seconds of the child)."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    out = subprocess.run(cmd, check=True, capture_output=True, text=True, **kw).stdout
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return out, (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--venv", help="virtualenv to use or create (default: a temporary one)")
    ap.add_argument("--reps", type=int, default=5, help="repetitions of each timing")
    ap.add_argument("--fine", default="",
                    help="comma-separated finer steps for the reference alone (equal-accuracy "
                         "comparison), e.g. 0.1,0.0015625,0.00078125 (the finest two give its "
                         "Richardson limit)")
    ap.add_argument("--no-build", action="store_true",
                    help="use the release binaries already in the target directory")
    args = ap.parse_args()
    tmp = tempfile.mkdtemp(prefix="wec-ref-")
    venv = args.venv or os.path.join(tmp, "venv")
    py = os.path.join(venv, "bin", "python")
    try:
        if not os.path.exists(py):
            subprocess.run([sys.executable, "-m", "venv", venv], check=True)
            subprocess.run([py, "-m", "pip", "install", "-q", "numba", "numpy"], check=True)
        if not args.no_build:
            subprocess.run(["cargo", "build", "--release", "-q", "-p", "wec-cli", "-p", "wec-time",
                            "--example", "reference_inputs"], check=True, cwd=ROOT)
        target = os.environ.get("CARGO_TARGET_DIR", os.path.join(ROOT, "target"))
        wec = os.path.join(target, "release", "wec")
        inputs = os.path.join(target, "release", "examples", "reference_inputs")
        data = os.path.join(tmp, "data")
        cmd = [inputs, data, str(args.reps)]
        if args.fine:
            cmd.append(",".join(t for t in args.fine.split(",") if t not in ("0.1", "0.05",
                                                                             "0.025")))
        subprocess.run(cmd, check=True, capture_output=True)
        case = json.load(open(os.path.join(data, "case.json")))
        worker = os.path.join(HERE, "worker.py")
        ref = json.loads(subprocess.run([py, worker, data, str(args.reps)], check=True,
                                        capture_output=True, text=True).stdout)
        wec_proc, ref_proc = [], []
        for _ in range(args.reps):
            _, c = child_cpu([wec] + README_CMD)
            wec_proc.append(c)
            _, c = child_cpu([py, worker, data, "0"])
            ref_proc.append(c)
        wr, rr = case["wec_cpu_per_run_s"], ref["cpu_per_run_s"]
        wp, rp = statistics.median(wec_proc), statistics.median(ref_proc)
        print(f"load average at the end: {os.getloadavg()}")
        print(f"wec: {wec}")
        print("| quantity | wec | reference (numba) | ratio reference / wec |")
        print("|---|---:|---:|---:|")
        print(f"| CPU per 2-h run at dt = 0.1 s, median of {args.reps} [ms] | "
              f"{1e3 * wr:.1f} | {1e3 * rr:.1f} | {rr / wr:.2f} |")
        print(f"| whole process, CPU, median of {args.reps} [s] | {wp:.3f} (README command, "
              f"Θ iteration: {case['thermal_runs']} runs) | {rp:.3f} (imports, JIT, one run) | "
              f"{rp / wp:.2f} |")
        print(f"| first call of the reference (JIT + run) [s] | | "
              f"{ref['first_call_cpu_s']:.3f} | |")
        w0 = case["wec_mean_power"]["0.025"]
        r0 = ref["mean_power"]["0.025"]
        for tag in ["0.1", "0.05", "0.025"]:
            w, r = case["wec_mean_power"][tag], ref["mean_power"][tag]
            print(f"| mean power at dt = {tag} s [W] (relative to wec at 0.025 s) | {w:.10e} "
                  f"({w / w0 - 1:+.2e}) | {r:.10e} ({r / w0 - 1:+.2e}) | |")
        print("Θ1 = {theta1:.6e}, Θ2 = {theta2:.6e}, V1(0) = {vol1:.6f} m³ "
              "(the charge of wec's Θ iteration at dt = 0.1 s, held fixed)".format(**case))
        print(f"wec CPU per run [s]: {case['wec_cpu_runs_s']}; reference: {ref['cpu_runs_s']}")
        print(f"wec right-hand sides per 2-h run: {case.get('wec_rhs_per_run')} (+ "
              f"{case.get('wec_event_forces_per_run')} force evaluations for events, "
              f"{case.get('wec_events_per_run')} events)")
        if args.fine:
            tags = args.fine.split(",")
            fr = json.loads(subprocess.run([py, worker, data, "fine", ",".join(tags)],
                                           check=True, capture_output=True, text=True).stdout)
            hs = sorted(tags, key=float)
            p1, p2 = fr["mean_power"][hs[0]], fr["mean_power"][hs[1]]
            r = float(hs[1]) / float(hs[0])
            lim = p1 + (p1 - p2) / (r - 1.0)  # first order
            wlim = case["wec_mean_power"]["0.025"]
            werr = abs(case["wec_mean_power"]["0.1"] / wlim - 1.0)
            print(f"reference, first-order Richardson limit from dt = {hs[0]}, {hs[1]}: "
                  f"{lim:.10e} W ({lim / wlim - 1:+.2e} from wec at 0.025 s); wec's error at "
                  f"dt = 0.1 s against its own 0.025-s value: {werr:.2e}")
            print("| reference dt [s] | mean power [W] | error against its own limit | "
                  "CPU of the run [s] | ratio to wec's CPU per run at dt = 0.1 s |")
            print("|---:|---:|---:|---:|---:|")
            for tag in sorted(tags, key=float, reverse=True):
                p = fr["mean_power"][tag]
                c = fr["cpu_run_s"][tag]
                print(f"| {tag} | {p:.10e} | {abs(p / lim - 1):.2e} | {c:.3f} | {c / wr:.1f} |")
        print(f"whole process CPU [s]: wec {wec_proc}; reference {ref_proc}")
        del r0
    finally:
        shutil.rmtree(tmp, ignore_errors=True)


if __name__ == "__main__":
    main()
