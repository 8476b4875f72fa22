#!/usr/bin/env python3
"""Bode plot of wind force -> terminal error from the linearised FSS, with scipy.

    PYTHONPATH=python /usr/bin/python3 examples/python/bode_wind_to_error.py [-o bode.png]

The linear model is fss.linearize (`fss linearize`): the coupled plant about its unloaded
equilibrium, x' = A x + B u, y = C x + D u, here from the input wind_fx_N (wind force along X at
the wind's application point) to the output terminal_error_x_m, uncontrolled (SAS command 0).
Two checks: the same transfer function from the matrices K, M, C of `fss modes` (fss.modes; the
cable platform carrying the cabin as one rigid body, terminal error e = dx + dphi x r_T), and the
linear model against the nonlinear simulation: one small measured wind force through
scipy.signal.lsim and through fss.simulate(wind=...).
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from scipy import linalg, signal  # noqa: E402

import fss  # noqa: E402


def skew(r):
    return np.array([[0, -r[2], r[1]], [r[2], 0, -r[0]], [-r[1], r[0], 0]])


def modes_model(model):
    """State space (A, B, C, D) of the uncontrolled FSS from K, M, C of fss.modes: state [q, q'] with
    q = (x, y, z, a, b, c) of the platform centre, input the wind force (N), outputs the terminal
    error (ex, ey, ez) in m."""
    md, p = fss.modes(model), model.params()
    K, M, Cd = (np.array(md[k]) for k in ("stiffness_matrix", "mass_matrix", "damping_matrix"))
    d = np.array(p["wind"]["direction"], float)
    d /= np.linalg.norm(d)
    arm = np.array(p["wind"]["application_point_m"], float)
    G = np.concatenate([d, np.cross(arm, d)])  # generalised force of a unit wind force
    Mi = np.linalg.inv(M)
    A = np.block([[np.zeros((6, 6)), np.eye(6)], [-Mi @ K, -Mi @ Cd]])
    B = np.concatenate([np.zeros(6), Mi @ G])[:, None]
    rT = np.array(p["derived"]["terminal_m"], float)
    C = np.hstack([np.eye(3), -skew(rT), np.zeros((3, 6))])  # e = dx + dphi x r_T
    return A, B, C, np.zeros((3, 1)), md


def freqresp(A, B, C, D, f):
    """H(jw) = C (jw I - A)^-1 B + D straight from the state space (a transfer-function polynomial
    of this order would be badly conditioned)."""
    n = A.shape[0]
    return np.array([(C @ linalg.solve(2j * np.pi * fk * np.eye(n) - A, B) + D)[0, 0] for fk in f])


ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("-o", "--output", default="bode_wind_to_error.png", help="figure file [bode_wind_to_error.png]")
args = ap.parse_args()

model = fss.Model("paper")
lin = fss.linearize(model)
iu, iy = lin.index("u", "wind_fx_N"), lin.index("y", "terminal_error_x_m")
Bw, Cy, Dy = lin.B[:, [iu]], lin.C[[iy], :], lin.D[[iy]][:, [iu]]
f = np.logspace(-3, 1, 4000)
H = freqresp(lin.A, Bw, Cy, Dy, f)
mag, phase = 20 * np.log10(np.abs(H)), np.degrees(np.unwrap(np.angle(H)))
Am, Bm, Cm, Dm, md = modes_model(model)
Hm = freqresp(Am, Bm, Cm[:1], Dm[:1], f)
dev = np.max(np.abs(Hm - H) / np.abs(H))

# check: a small measured force (band-limited noise, 100 N RMS) through both models, 120 s from rest
dt, n = model.dt_s, 12001
rng = np.random.default_rng(1)
force = np.convolve(rng.standard_normal(n + 200), np.ones(200) / 200, mode="same")[:n]
force *= 100.0 / force.std()
force[:100] *= np.linspace(0, 1, 100)  # start from zero, as from rest
run = fss.simulate(model, control="none", duration=(n - 1) * dt, wind=force, overrides={"sim.start": "rest"})
t = run.series["t_s"]
_, y, _ = signal.lsim(signal.StateSpace(lin.A, Bw, Cy, Dy), force[: len(t)], t)
ex_sim, ex_lin = run.series["ex_m"], np.ravel(y)
rel = np.sqrt(np.mean((ex_sim - ex_lin) ** 2)) / np.sqrt(np.mean(ex_sim ** 2))

fig, (a1, a2, a3) = plt.subplots(3, 1, figsize=(7, 8.5), gridspec_kw={"height_ratios": [2, 1.2, 1.6]})
a1.loglog(f, 10 ** (mag / 20) * 1e3, color="tab:blue", label="fss.linearize")
a1.loglog(f, np.abs(Hm) * 1e3, "--", color="tab:orange", lw=1,
          label=f"from K, M, C of fss.modes (max deviation {dev * 100:.2g} %)")
for k, mode in enumerate(md["modes"]):
    a1.axvline(mode["frequency_hz"], color="grey", ls=":", lw=0.8)
    a1.text(mode["frequency_hz"], 10 ** (mag.max() / 20) * 1e3 * (0.25 if k % 2 else 1), f" {mode['dominant']}",
            fontsize=7, color="grey", va="top")
a1.set_ylabel("|ex / F| (mm/N)")
a1.set_title("Wind force along X -> terminal error ex, uncontrolled (fss.linearize)", fontsize=10)
a1.legend(fontsize=8, loc="lower left")
a1.grid(alpha=0.3, which="both")
a2.semilogx(f, phase, color="tab:blue")
a2.semilogx(f, np.degrees(np.unwrap(np.angle(Hm))), "--", color="tab:orange", lw=1)
a2.set_ylabel("phase (deg)")
a2.set_yticks([-180, -90, 0, 90, 180])
a2.set_xlabel("frequency (Hz)")
a2.grid(alpha=0.3, which="both")
a3.plot(t, ex_sim * 1e3, color="k", lw=1.2, label="fss.simulate (nonlinear)")
a3.plot(t, ex_lin * 1e3, "--", color="tab:orange", lw=1, label="scipy lsim (linear model)")
a3.set_xlabel("t (s)")
a3.set_ylabel("ex (mm)")
a3.set_title(f"check: 100 N RMS measured force; RMS difference {rel * 100:.2f} % of the signal", fontsize=9)
a3.legend(fontsize=8)
a3.grid(alpha=0.3)
fig.tight_layout()
fig.savefig(args.output, dpi=120)
print(f"static compliance |ex/F| at 1 mHz: {10 ** (mag[0] / 20) * 1e3:.4g} mm/N; peak at "
      f"{f[np.argmax(mag)]:.3f} Hz; fss.modes model deviates by at most {dev * 100:.2g} %; linear vs nonlinear ex: "
      f"RMS difference {rel * 100:.2f} %; wrote {args.output}")
if dev > 0.01:
    raise SystemExit(f"fss.linearize and the model from fss.modes differ by {dev * 100:.2g} % (more than 1 %)")
if rel > 0.05:
    raise SystemExit(f"the linear model misses the simulation by {rel * 100:.1f} % (more than 5 %)")
