"""Python call overhead and a 2-hour time-domain run, Python against the CLI (docs/performance.md).

Usage, from the repository root with the wheel installed in the venv:
    python bench/python_overhead.py target/release/wec
"""
import statistics, subprocess, time, sys, os
import wec
WEC = sys.argv[1]
def med(f, n):
    ts = []
    for _ in range(n):
        t = time.perf_counter(); f(); ts.append(time.perf_counter() - t)
    return statistics.median(ts), min(ts)
case = wec.Case({"hydro": {"h": {"hemisphere": {"radius": 5}}}, "body": [{"name": "body", "hydro": "h"}],
                 "pto": [{"name": "pto", "body": "body", "damping": 4e5}],
                 "waves": {"kind": "regular", "period": 9, "amplitude": 1}, "analysis": {"domain": "frequency"}})
case.run()
r1 = med(lambda: case.run(), 200)
r2 = med(lambda: wec.freq(radius=5, period=9, amplitude=1, damping=4e5), 200)
r3 = med(lambda: subprocess.run([WEC, "freq", "--radius", "5", "--period", "9", "--amplitude", "1", "--damping", "4e5", "--json"], capture_output=True, check=True), 30)
r4 = med(lambda: subprocess.run([WEC, "run", "examples/python/fd-hemisphere.toml", "--json"], capture_output=True, check=True), 30) if os.path.exists("examples/python/fd-hemisphere.toml") else None
print("FD prepared Case.run: median %.3f ms (min %.3f)" % (r1[0]*1e3, r1[1]*1e3))
print("FD wec.freq (dict->TOML->Case->run): median %.3f ms (min %.3f)" % (r2[0]*1e3, r2[1]*1e3))
print("FD CLI wec freq process: median %.3f ms (min %.3f)" % (r3[0]*1e3, r3[1]*1e3))
if r4: print("FD CLI wec run process: median %.3f ms (min %.3f)" % (r4[0]*1e3, r4[1]*1e3))
kw = dict(radius=5, spectrum="pm", hs=2, te=9, damping=4e5, duration=7200)
t_py = med(lambda: wec.time(**kw), 3)
t_cli = med(lambda: subprocess.run([WEC, "time", "--radius", "5", "--spectrum", "pm", "--hs", "2", "--te", "9", "--damping", "4e5", "--duration", "7200", "--json"], capture_output=True, check=True), 3)
print("TD 2 h wec.time: median %.3f s (min %.3f)" % t_py)
print("TD 2 h CLI wec time: median %.3f s (min %.3f)" % t_cli)
