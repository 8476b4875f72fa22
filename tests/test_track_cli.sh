#!/usr/bin/env bash
# fss simulate --path: a plan CSV drives the run (docs/tracking.md); bad plans and settings exit 2.
set -uo pipefail
source "$(dirname "$0")/cli_test_lib.sh"
py() { python3 -c "$@"; }

# a small plan in the columns of fss plan --csv: the platform moves 0.35 m along Y in 30 s, tilted
# 0.1 rad about X, the A axis turning back by the same angle
{
  echo "t_s,hour_angle_h,platform_x_m,platform_y_m,platform_z_m,platform_phi_x_rad,platform_phi_y_rad,platform_phi_z_rad,theta_a_rad,theta_b_rad,flag_statics"
  for i in 0 5 10 15 20 25 30; do
    py "t=$i; print('%g,0,10,%.6f,152,0.1,0,0,-0.1,0,0' % (t, -3.5 + 0.0116 * t))"
  done
} >"$tmp/plan.csv"

"$FSS_BIN" simulate --preset physical --set wind.area_m2=0 --duration 40 --path "$tmp/plan.csv" --json \
  --csv "$tmp/t.csv" --every 100 >"$tmp/t.json" && ok || bad "simulate --path"
py 'import json,sys; d=json.load(open(sys.argv[1]))
assert d["tracking"] is True and d["diverged"] is False, d
assert d["terminal_error_rms_m"] < 0.01, d["terminal_error_rms_m"]
assert 0 < d["winch_speed_max_mps"] < 0.05 and d["cable_tension_min_N"] > 0' "$tmp/t.json" && ok || bad "tracking summary"
# the target moves with the plan: 0.35 m along Y over the run
py 'import csv,sys
rows=[r for r in csv.DictReader(l for l in open(sys.argv[1]) if not l.startswith("#"))]
dy=float(rows[-1]["targety_m"])-float(rows[0]["targety_m"]); assert abs(dy-0.348) < 1e-3, dy' "$tmp/t.csv" && ok || bad "moving target"

# sim.start=equilibrium: the run starts at rest where the mean wind (on a 150 m^2 cabin, next to no turbulence)
# balances the platform on the plan's first lengths: no acceleration at t = 0, where a start at rest has
# the mean wind's F/m (about 0.17 m/s^2)
for st in rest equilibrium; do
  "$FSS_BIN" simulate --preset physical --set wind.area_m2=150 --set wind.kappa=1e-20 --set sim.start=$st --duration 1 \
    --path "$tmp/plan.csv" --control none --json --csv "$tmp/s-$st.csv" --every 1 >"$tmp/s-$st.json" 2>/dev/null \
    && ok || bad "simulate --path, sim.start=$st"
done
py 'import csv,json,sys
def a0(f):
    r=next(csv.DictReader(l for l in open(f) if not l.startswith("#")))
    return sum(float(r[k])**2 for k in ("axC_mps2","ayC_mps2","azC_mps2"))**0.5
assert json.load(open(sys.argv[1]+"/s-equilibrium.json"))["start"] == "equilibrium"
ar, ae = a0(sys.argv[1]+"/s-rest.csv"), a0(sys.argv[1]+"/s-equilibrium.csv")
assert ar > 0.1 and ae < 1e-6 * ar, (ar, ae)' "$tmp" && ok || bad "the equilibrium start is balanced"
# no equilibrium (a mean wind lifting the cabin by ten times its weight): a message naming sim.start, exit 3,
# nothing written
"$FSS_BIN" simulate --preset physical --set wind.area_m2=150 --set wind.v10_mps=100 --set wind.direction=0,0,1 \
  --set sim.start=equilibrium --duration 5 --path "$tmp/plan.csv" --csv "$tmp/no-eq.csv" >/dev/null 2>"$tmp/e0" \
  && bad "no equilibrium accepted" || { [ $? -eq 3 ] && grep -q "sim.start=equilibrium" "$tmp/e0" && [ ! -e "$tmp/no-eq.csv" ] && ok || bad "no equilibrium: $(cat "$tmp/e0")"; }

# the paper preset's perturbation convention cannot track: exit 2, a message naming the field
"$FSS_BIN" simulate --duration 5 --path "$tmp/plan.csv" >/dev/null 2>"$tmp/e1" && bad "paper preset accepted" || { [ $? -eq 2 ] && grep -q "cable.convention" "$tmp/e1" && ok || bad "paper preset: $(cat "$tmp/e1")"; }
# a plan without a needed column, times not increasing, a flagged row: exit 2, nothing written
cut -d, -f1-5 "$tmp/plan.csv" >"$tmp/p2.csv"
"$FSS_BIN" simulate --preset physical --duration 5 --path "$tmp/p2.csv" --csv "$tmp/no.csv" 2>"$tmp/e2" && bad "missing column accepted" || { [ $? -eq 2 ] && grep -q "platform_phi_x_rad" "$tmp/e2" && [ ! -e "$tmp/no.csv" ] && ok || bad "missing column: $(cat "$tmp/e2")"; }
sed '3s/^5,/0,/' "$tmp/plan.csv" >"$tmp/p3.csv"
"$FSS_BIN" simulate --preset physical --duration 5 --path "$tmp/p3.csv" 2>"$tmp/e3" && bad "times accepted" || { [ $? -eq 2 ] && grep -q "line 3" "$tmp/e3" && ok || bad "times: $(cat "$tmp/e3")"; }
sed '4s/,0$/,1/' "$tmp/plan.csv" >"$tmp/p4.csv"
"$FSS_BIN" simulate --preset physical --duration 5 --path "$tmp/p4.csv" 2>"$tmp/e4" && bad "flagged row accepted" || { [ $? -eq 2 ] && grep -q "flag_statics" "$tmp/e4" && ok || bad "flagged: $(cat "$tmp/e4")"; }
printf 't_s,thetaA_rad,thetaB_rad\n0,0,0\n' >"$tmp/ab.csv"
"$FSS_BIN" simulate --preset physical --duration 5 --path "$tmp/plan.csv" --ab "$tmp/ab.csv" 2>"$tmp/e5" && bad "--ab with --path" || { [ $? -eq 2 ] && grep -q -- "--ab" "$tmp/e5" && ok || bad "--ab: $(cat "$tmp/e5")"; }
cli_test_done test_track_cli
