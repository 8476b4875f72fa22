#!/usr/bin/env python3
"""CPU time per step of fss.simulate: built-in and Python controllers (docs/python.md, Speed).

    PYTHONPATH=python /usr/bin/python3 examples/python/speed.py
"""
import resource

import fss

model = fss.Model(overrides={"sim.duration_s": 60})
steps = 6000


def cpu_s():
    r = resource.getrusage(resource.RUSAGE_SELF)
    return r.ru_utime + r.ru_stime


def hold(meas):
    return None


def dynamic(meas, lam=2.6):  # Sect. 8.2 in Python (the measured frame)
    if not meas.accel_new:
        return None
    R, a, e = meas.R_GB, meas.accel_mps2, meas.accel_radps2
    ta = [lam * (R[0][i] * a[0] + R[1][i] * a[1] + R[2][i] * a[2]) for i in range(3)]
    te = [lam * (R[0][i] * e[0] + R[1][i] * e[1] + R[2][i] * e[2]) for i in range(3)]
    return ta, te


runs = [("built-in none, series=False", dict(control="none", series=False, stability=False)),
        ("built-in dynamic, series=False", dict(control="dynamic", series=False, stability=False)),
        ("built-in dynamic, series every step", dict(control="dynamic", stability=False)),
        ("built-in dynamic, series=False, stability=True", dict(control="dynamic", series=False)),
        ("Python controller that holds, series=False", dict(control=hold, series=False)),
        ("Python dynamic controller, series=False", dict(control=dynamic, series=False))]
for label, kw in runs:
    best = float("inf")
    for _ in range(3):
        t = cpu_s()
        fss.simulate(model, **kw)
        best = min(best, cpu_s() - t)
    print(f"{label:48s} {best / steps * 1e6:6.1f} us/step ({best:.3f} s CPU for 60 s)")
