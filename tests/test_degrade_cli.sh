#!/usr/bin/env bash
# The truth's faults from the command line (docs/sim.md, "Faults"): a pose outage and a saturated SAS leg through
# `fss simulate --set`, their counts in the JSON summary and the summary line; a run without them says nothing of
# them; robust's leg monitor declares the stuck leg (also across a tracking run's hand-overs); bad values name the field.
set -uo pipefail
source "$(dirname "$0")/cli_test_lib.sh"
py() { python3 -c "$@"; }
phys=(simulate --preset physical --control lqg --duration 120)

# a 10 s outage from t = 100 s: its 100 poses (10 Hz) lost, one event, the estimator ~10 s without a pose
"$FSS_BIN" "${phys[@]}" --set sensors.pose_outage_start_s=100 --set sensors.pose_outage_duration_s=10 --json \
  >"$tmp/o.json" 2>"$tmp/o.err" && ok || bad "outage run: $(cat "$tmp/o.err")"
py 'import json,sys; d=json.load(open(sys.argv[1]))
assert d["poses_sampled"] == 1200 and d["poses_lost"] == d["poses_lost_outage"] == 100 and d["pose_outage_events"] == 1, d
assert d["poses_delivered"] == 1100 and not d["diverged"], d
assert 9.5 < d["pose_fusion_lost_s"] <= 10 and 10 < d["pose_fusion_gap_max_s"] < 10.5, d
assert d["leg_saturated_steps"] == d["leg_saturation_events"] == 0, d' "$tmp/o.json" && ok || bad "outage keys: $(cat "$tmp/o.json")"
grep -q "warning: the estimator ran .* s in all without an expected pose" "$tmp/o.err" && ok || bad "outage: no warning"
"$FSS_BIN" "${phys[@]}" --set sensors.pose_outage_start_s=100 --set sensors.pose_outage_duration_s=10 >"$tmp/o.txt" 2>/dev/null \
  && ok || bad "outage summary"
grep -q "100 poses lost in the pose outage (sensors.pose_outage_\*)" "$tmp/o.txt" && ok || bad "outage summary line: $(cat "$tmp/o.txt")"
grep -q "sensors.pose_dropout" "$tmp/o.txt" && bad "an outage is not a dropout: $(cat "$tmp/o.txt")" || ok

# leg 3 stuck: limited in (nearly) every step, entered once, stable; said in the summary line
"$FSS_BIN" "${phys[@]}" --set sas.leg_saturated=3 --set sas.leg_saturation_speed_mps=0 --json >"$tmp/l.json" 2>/dev/null \
  && ok || bad "leg run"
py 'import json,sys; d=json.load(open(sys.argv[1]))
assert not d["diverged"] and d["leg_saturation_events"] == 1 and 11000 < d["leg_saturated_steps"] <= d["steps"], d
assert d["pose_outage_events"] == 0 and d["poses_lost"] == 0, d' "$tmp/l.json" && ok || bad "leg keys: $(cat "$tmp/l.json")"
"$FSS_BIN" "${phys[@]}" --set sas.leg_saturated=3 --set sas.leg_saturation_speed_mps=0 >"$tmp/l.txt" 2>/dev/null && ok || bad "leg summary"
grep -q "leg 3 at its speed limit in [0-9]* steps, 1 times (sas.leg_saturated)" "$tmp/l.txt" && ok || bad "leg summary line: $(cat "$tmp/l.txt")"

# no fault: nothing said of them, zero counts
"$FSS_BIN" simulate --preset physical --control lqg --duration 10 >"$tmp/n.txt" 2>&1 && ok || bad "nominal run"
grep -q "outage\|speed limit" "$tmp/n.txt" && bad "the nominal run speaks of faults: $(cat "$tmp/n.txt")" || ok

# robust's leg monitor (docs/lqg.md, "A stuck leg"): leg 3 stuck under legs servoed each on its own is declared
# limited within a second and held, the run stays well inside the requirement; said in the summary line; nothing
# declared without a fault
rob=(simulate --preset physical --control robust --duration 120 --set sas.leg_saturated=3 --set sas.leg_saturation_response=legs)
"$FSS_BIN" "${rob[@]}" --json >"$tmp/r.json" 2>/dev/null && ok || bad "robust leg run"
py 'import json,sys; d=json.load(open(sys.argv[1]))
assert d["leg_fault_detected"] == 3 and 0.5 <= d["leg_fault_detected_at_s"] < 1 and d["leg_fault_limit_mps"] < 1e-4, d
assert not d["diverged"] and d["pointing_error_rms_arcmin"] < 1 and d["limits"]["leg_stroke"]["steps"] == 0, d' "$tmp/r.json" \
  && ok || bad "robust leg keys: $(cat "$tmp/r.json")"
"$FSS_BIN" "${rob[@]}" --duration 5 >"$tmp/r.txt" 2>/dev/null && ok || bad "robust leg summary"
grep -q "controller: leg 3 declared limited (at most 0.00 mm/s) at t = 0.5[0-9] s, held since (control.robust.leg_fault_detection)" "$tmp/r.txt" \
  && ok || bad "robust leg summary line: $(cat "$tmp/r.txt")"
"$FSS_BIN" simulate --preset physical --control robust --duration 20 --json >"$tmp/rn.json" 2>/dev/null && ok || bad "robust nominal"
py 'import json,sys; d=json.load(open(sys.argv[1]))
assert d["leg_fault_detected"] == 0 and d["leg_fault_detected_at_s"] is None and d["leg_shortfall_max_s"] < 0.5, d' "$tmp/rn.json" \
  && ok || bad "robust nominal keys: $(cat "$tmp/rn.json")"
# ... and through a tracking run's hand-overs from one scheduled design to the next (every 10 s here)
"$FSS_BIN" plan --preset physical --dec-deg 30 --ha-from-h -0.05 --ha-to-h 0.05 --dt 10 --csv "$tmp/p.csv" >/dev/null 2>&1 \
  && ok || bad "plan"
"$FSS_BIN" "${rob[@]}" --path "$tmp/p.csv" --duration 100 --set sim.start=rest --set control.robust.track_interval_s=10 --json \
  >"$tmp/t.json" 2>/dev/null && ok || bad "robust tracking leg run"
py 'import json,sys; d=json.load(open(sys.argv[1]))
assert d["tracking"] and d["leg_fault_detected"] == 3 and not d["diverged"] and d["pointing_error_rms_arcmin"] < 1, d' "$tmp/t.json" \
  && ok || bad "robust tracking leg keys: $(cat "$tmp/t.json")"

# bad values name the field
expect_fail "sensors.pose_outage_start_s" "$FSS_BIN" simulate --duration 1 --set sensors.pose_outage_start_s=-5
expect_fail "sensors.pose_outage_duration_s" "$FSS_BIN" simulate --duration 1 --set sensors.pose_outage_duration_s=x
expect_fail "sas.leg_saturated" "$FSS_BIN" simulate --duration 1 --set sas.leg_saturated=7
expect_fail "sas.leg_saturation_speed_mps" "$FSS_BIN" simulate --duration 1 --set sas.leg_saturation_speed_mps=-1
expect_fail "sas.leg_saturation_response" "$FSS_BIN" simulate --duration 1 --set sas.leg_saturation_response=some
expect_fail "sas.leg_saturated=2" "$FSS_BIN" simulate --duration 1 --control kinematic --kinematic-mode continuous --set sas.leg_saturated=2
cli_test_done test_degrade_cli
