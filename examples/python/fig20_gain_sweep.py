#!/usr/bin/env python3
"""Fig. 20 of Shao et al. (2011) from Python: terminal RMS error of dynamic vibration suppression
against the acceleration gain lambda, mean +- standard deviation over wind seeds.

    PYTHONPATH=python /usr/bin/python3 examples/python/fig20_gain_sweep.py [--quick] [-o fig20.png]

Every run is libfss's (fss.sweep is `fss sweep --json`); this script only plots.
"""
import argparse

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

import fss  # noqa: E402

ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
ap.add_argument("--quick", action="store_true", help="120 s runs, 9 gains, 2 seeds (seconds instead of minutes)")
ap.add_argument("--seeds", type=int, default=3, help="wind seeds per gain [3]")
ap.add_argument("--duration", type=float, default=300.0, help="length of each run, s [300]")
ap.add_argument("--step", type=float, default=0.25, help="gain spacing [0.25]")
ap.add_argument("-o", "--output", default="fig20_gain_sweep.png", help="figure file [fig20_gain_sweep.png]")
args = ap.parse_args()
if args.quick:
    args.seeds, args.duration, args.step = 2, 120.0, 0.5

model = fss.Model("paper", overrides={"sim.duration_s": args.duration})
gains = [i * args.step for i in range(int(round(4.0 / args.step)) + 1)]  # 0 .. 4, as fss sweep's grid
res = fss.sweep(model, gains, seeds=args.seeds)

g = np.array(res["gains"])
mean = np.array([np.nan if v is None else v for v in res["terminal_error_rms_m_mean"]]) * 1e3
std = np.array([np.nan if v is None else v for v in res["terminal_error_rms_m_std"]]) * 1e3
div = np.array(res["diverged_count"])

fig, ax = plt.subplots(figsize=(7, 4.2))
ax.fill_between(g, mean - std, mean + std, color="tab:blue", alpha=0.25, label=f"± 1 std over {args.seeds} seeds")
ax.plot(g, mean, "o-", color="tab:blue", ms=4, label="fss (mean)")
if np.any(div):
    ax.plot(g[div > 0], np.zeros(np.sum(div > 0)), "x", color="k", label="a seed diverged")
ax.plot([2.6], [4.3], "*", color="tab:red", ms=12, label="paper optimum (λ = 2.6, 4.3 mm)")
if res["best_gain"] is not None:
    ax.axvline(res["best_gain"], color="grey", ls=":", label=f"best gain here: {res['best_gain']:.2f}")
ax.set_xlabel("acceleration gain λ (gain = gain_rot)")
ax.set_ylabel("terminal error, RMS (mm)")
ax.set_title(f"Fig. 20: dynamic suppression, v10 = {model.get('wind.v10_mps')} m/s, {args.duration:g} s runs")
ax.set_xlim(0, 4)
ax.set_ylim(bottom=0)
ax.grid(alpha=0.3)
ax.legend(fontsize=8)
fig.tight_layout()
fig.savefig(args.output, dpi=120)
print(f"best gain {res['best_gain']}: {res['best_rms_m'] * 1e3:.2f} mm RMS; {res['diverged_total']} diverged runs; "
      f"wrote {args.output}")
