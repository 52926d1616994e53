#!/usr/bin/env python3
"""Timing of `wec sweep` (docs/performance.md, "Sea-state sweeps"): wall and CPU time
(children's user + system) of whole runs, medians of N repeats.

Run from the repository root after `cargo build --release -p wec-cli`:
    python3 bench/sweep/bench.py [--repeats 5] [--td]
Grids are written to a temporary directory as copies of examples/rm3-sweep.toml and
examples/hemisphere-hydraulic-sweep.toml with their [sweep] tables replaced.
"""
import argparse, os, re, resource, statistics, subprocess, tempfile, time

ROOT = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WEC = os.path.join(ROOT, "target", "release", "wec")


def grid_case(src, tmp, name, hs, te, extra=""):
    text = open(os.path.join(ROOT, "examples", src)).read()
    text = text.replace('"../data/', '"%s/data/' % ROOT)
    text = re.sub(r"^\[sweep\].*", "", text, flags=re.S | re.M)
    text += "[sweep]\nhs = %s\nte = %s\n%s" % (hs, te, extra)
    p = os.path.join(tmp, name)
    open(p, "w").write(text)
    return p


def run(args, repeats):
    walls, cpus = [], []
    for _ in range(repeats):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        t = time.perf_counter()
        subprocess.run([WEC] + args, check=True, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        walls.append(time.perf_counter() - t)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        cpus.append(after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return statistics.median(walls), statistics.median(cpus)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--td", action="store_true", help="also the 10 x 10 hydraulic time-domain matrix")
    a = ap.parse_args()
    print("load average before:", os.getloadavg())
    with tempfile.TemporaryDirectory() as tmp:
        rows = []
        for n, hs, te in [
            (100, "{ from = 1.0, to = 10.0, step = 1.0 }", "{ from = 4.0, to = 22.0, step = 2.0 }"),
            (400, "{ from = 0.5, to = 10.0, step = 0.5 }", "{ from = 4.0, to = 23.0, step = 1.0 }"),
            (1600, "{ from = 0.25, to = 10.0, step = 0.25 }", "{ from = 4.0, to = 23.5, step = 0.5 }"),
        ]:
            case = grid_case("rm3-sweep.toml", tmp, "rm3-%d.toml" % n, hs, te)
            for threads in ["1", "2"]:
                w, c = run(["sweep", case, "--quiet", "--threads", threads, "--optimize", "damping"], a.repeats)
                rows.append(("RM3 FD, damping optimised", n, threads, w, c))
            if n == 400:
                # Same-run baseline: the same grid with the case's fixed damping (no optimisation).
                text = open(case).read().replace('optimize = "damping"', "")
                fixed = os.path.join(tmp, "rm3-fixed.toml")
                open(fixed, "w").write(text)
                for threads in ["1", "2"]:
                    w, c = run(["sweep", fixed, "--quiet", "--threads", threads], a.repeats)
                    rows.append(("RM3 FD, fixed damping (baseline)", n, threads, w, c))
        if a.td:
            case = grid_case(
                "hemisphere-hydraulic-sweep.toml", tmp, "hemi-100.toml",
                "{ from = 0.5, to = 5.0, step = 0.5 }", "{ from = 5.0, to = 14.0, step = 1.0 }",
            )
            w, c = run(["sweep", case, "--quiet", "--threads", "2", "--failed-as-zero"], 1)
            rows.append(("hemisphere TD hydraulic, G optimised, 30-min runs", 100, "2", w, c))
        print("| sweep | cells | threads | wall median [s] | CPU median [s] | wall per cell [ms] |")
        print("|---|---|---|---|---|---|")
        for name, n, th, w, c in rows:
            print("| %s | %d | %s | %.3f | %.3f | %.2f |" % (name, n, th, w, c, 1000 * w / n))
    print("load average after:", os.getloadavg())


if __name__ == "__main__":
    main()
