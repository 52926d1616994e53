"""The RM3 frequency-domain sweep (damping optimised per cell) over PacWave's 32 clusters:
wec.sweep in local Rust threads against a Dask LocalCluster of 2 worker processes
(docs/performance.md). Usage, from the repository root: python bench/python_sweep.py"""
import statistics
import time

import pandas as pd
import distributed

import wec

t = pd.read_csv("data/sites/pacwave_cluster_32.csv")
sea = pd.DataFrame({"hs": t["Hm0"], "te": t["Te"], "weight": t["weights"]})
case = wec.Case("examples/rm3-sweep.toml")


def med(f, n=5):
    ts = []
    for _ in range(n):
        t0 = time.perf_counter()
        r = f()
        ts.append(time.perf_counter() - t0)
    return statistics.median(ts), r


def main():
    loc_t, loc = med(lambda: wec.sweep(case, sea, progress=False))
    t0 = time.perf_counter()
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  dashboard_address=None, host="127.0.0.1") as cl, distributed.Client(cl) as client:
        start = time.perf_counter() - t0
        wec.sweep(case, sea, client=client)  # warm the workers (import wec, first case parse)
        d_t, d = med(lambda: wec.sweep(case, sea, client=client))
        d1_t, _ = med(lambda: wec.sweep(case, sea, client=client, chunks=2))
    print(f"cells {len(sea)}; local {loc_t*1e3:.1f} ms; LocalCluster(2) chunks=4 {d_t*1e3:.1f} ms "
          f"(ratio {d_t/loc_t:.2f}); chunks=2 {d1_t*1e3:.1f} ms (ratio {d1_t/loc_t:.2f}); cluster start {start:.2f} s; "
          f"identical: {d.json_text == loc.json_text}; MAEP {loc.maep_kwh:.6g} kWh/yr")


if __name__ == "__main__":  # worker processes re-import this file
    main()
