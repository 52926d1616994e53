"""Independent reference integrator of the §3.7.5 hydraulic case (run inside the venv).

A deliberately simple fixed-step scheme, written for this benchmark (not derived from
`wec`'s solver): per step of length h one trapezoidal convolution sum over the stored
velocities (the memory function at k h, k = 0..N, half weights at both ends), the
isentropic gas pressures p_i = Θ_i (V_i / m_i)^(-γ), a Coulomb force Φ = Sc (p1 - p2)
opposing the motion, stick (v = 0) while the hydrodynamic force is at most Φ, a velocity that
would change sign stopped at 0, semi-implicit Euler for the body and explicit Euler for the
HP gas volume V1' = G Sc² (p1 - p2) - Sc |v|; the absorbed energy is ∫ Φ |v| dt.
First order in h (the stick-slip switch is taken at step ends, not located).

Usage: python worker.py DIR [reps]   (DIR from the reference_inputs example; prints JSON;
reps = 0: one run at h = 0.1 s only, for the whole-process time)
       python worker.py DIR fine TAGS  (one run at each finer step of the comma-separated
TAGS, the excitation synthesised here from DIR/components.f64 by the three-term cosine
recurrence re-seeded every 512 samples; CPU time of the run alone and of the synthesis)
"""
import json
import sys
import time

import numpy as np
from numba import njit


@njit(cache=False, fastmath=False)
def integrate(g, fe, h, mass, k_h, sc, gq, m1, m2, v0, gamma, th1, th2, vol1):
    nw = g.shape[0] - 1
    steps = fe.shape[0] - 1
    w = g * h
    w[0] *= 0.5
    w[nw] *= 0.5
    hist = np.zeros(2 * (nw + 1))  # double ring buffer: window is hist[pos:pos+nw+1]
    pos = 0
    x = 0.0
    v = 0.0
    energy = 0.0
    for n in range(steps):
        pos = nw if pos == 0 else pos - 1
        hist[pos] = v
        hist[pos + nw + 1] = v
        conv = 0.0
        for k in range(nw + 1):
            conv += w[k] * hist[pos + k]
        p1 = th1 * (vol1 / m1) ** (-gamma)
        p2 = th2 * ((v0 - vol1) / m2) ** (-gamma)
        dp = p1 - p2
        phi = sc * dp if dp > 0.0 else 0.0
        f = fe[n] - conv - k_h * x
        if v == 0.0:
            if abs(f) <= phi:
                a = 0.0
            else:
                a = (f - phi * np.sign(f)) / mass
        else:
            a = (f - phi * np.sign(v)) / mass
        vn = v + h * a
        if v != 0.0 and vn * v < 0.0:
            vn = 0.0
        x += h * vn
        qm = gq * sc * sc * dp if dp > 0.0 else 0.0
        vol1 += h * (qm - sc * abs(vn))
        energy += h * phi * abs(vn)
        v = vn
    return energy / (steps * h)


@njit(cache=False, fastmath=False)
def synthesise(omega, amp, phase, h, steps):
    """f(k h) = sum_i amp_i cos(omega_i k h + phase_i), k = 0..steps (recurrence)."""
    m = omega.shape[0]
    out = np.zeros(steps + 1)
    c2 = 2.0 * np.cos(omega * h)
    u0 = np.zeros(m)
    u1 = np.zeros(m)
    for k in range(steps + 1):
        if k % 512 == 0:
            t = k * h
            s = 0.0
            for i in range(m):
                u0[i] = amp[i] * np.cos(omega[i] * (t - h) + phase[i])
                u1[i] = amp[i] * np.cos(omega[i] * t + phase[i])
                s += u1[i]
        else:
            s = 0.0
            for i in range(m):
                nx = c2[i] * u1[i] - u0[i]
                u0[i] = u1[i]
                u1[i] = nx
                s += nx
        out[k] = s
    return out


def fine(d, tags):
    c = json.load(open(f"{d}/case.json"))
    comp = np.fromfile(f"{d}/components.f64", dtype="<f8")
    m = comp.shape[0] // 3
    omega, amp, phase = comp[:m], comp[m:2 * m], comp[2 * m:]
    args = (c["mass_total"], c["stiffness"], c["ram_area"], c["control_g"], c["m1"], c["m2"],
            c["v0"], c["gamma"], c["theta1"], c["theta2"], c["vol1"])
    # Compile both on a short case first.
    g = np.fromfile(f"{d}/g_0.1.f64", dtype="<f8")
    synthesise(omega, amp, phase, 0.1, 100)
    integrate(g.copy(), np.zeros(200), 0.1, *args)
    out = {"mean_power": {}, "cpu_run_s": {}, "cpu_synthesis_s": {}}
    for tag in tags:
        h = float(tag)
        steps = int(round(c["duration"] / h))
        c0 = time.process_time()
        fe = synthesise(omega, amp, phase, h, steps)
        c1 = time.process_time()
        g = np.fromfile(f"{d}/g_{tag}.f64", dtype="<f8")
        p = integrate(g, fe, h, *args)
        c2 = time.process_time()
        out["mean_power"][tag] = p
        out["cpu_run_s"][tag] = c2 - c1
        out["cpu_synthesis_s"][tag] = c1 - c0
        print(json.dumps({"tag": tag, "mean_power": p, "cpu_run_s": c2 - c1}), file=sys.stderr,
              flush=True)
    print(json.dumps(out))


def main():
    d = sys.argv[1]
    if len(sys.argv) > 2 and sys.argv[2] == "fine":
        fine(d, sys.argv[3].split(","))
        return
    reps = int(sys.argv[2]) if len(sys.argv) > 2 else 5
    c = json.load(open(f"{d}/case.json"))
    if reps == 0:
        # The whole process of one 2-h run at h = 0.1 s: imports, compilation, the run.
        g = np.fromfile(f"{d}/g_0.1.f64", dtype="<f8")
        fe = np.fromfile(f"{d}/fe_0.1.f64", dtype="<f8")
        p = integrate(g, fe, 0.1, c["mass_total"], c["stiffness"], c["ram_area"],
                      c["control_g"], c["m1"], c["m2"], c["v0"], c["gamma"], c["theta1"],
                      c["theta2"], c["vol1"])
        print(json.dumps({"mean_power": p}))
        return
    args = lambda h: (c["mass_total"], c["stiffness"], c["ram_area"], c["control_g"],
                      c["m1"], c["m2"], c["v0"], c["gamma"], c["theta1"], c["theta2"], c["vol1"])
    out = {"mean_power": {}}
    t0 = time.process_time()
    for tag in ["0.1", "0.05", "0.025"]:
        h = float(tag)
        g = np.fromfile(f"{d}/g_{tag}.f64", dtype="<f8")
        fe = np.fromfile(f"{d}/fe_{tag}.f64", dtype="<f8")
        p = integrate(g.copy(), fe, h, *args(h))  # the first call compiles
        if tag == "0.1":
            out["first_call_cpu_s"] = time.process_time() - t0
            cpu = []
            for _ in range(reps):
                c0 = time.process_time()
                integrate(g.copy(), fe, h, *args(h))
                cpu.append(time.process_time() - c0)
            cpu.sort()
            out["cpu_per_run_s"] = cpu[len(cpu) // 2]
            out["cpu_runs_s"] = cpu
        out["mean_power"][tag] = p
    print(json.dumps(out))


if __name__ == "__main__":
    main()
