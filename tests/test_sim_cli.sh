#!/usr/bin/env bash
# fss simulate / fss sweep from the command line: outputs, divergence as a result, wind and
# rotator files, bad input, determinism across --jobs.
set -uo pipefail
source "$(dirname "$0")/cli_test_lib.sh"
py() { python3 -c "$@"; }

# a short run with a CSV and the JSON summary
"$FSS_BIN" simulate --control dynamic --duration 20 --csv "$tmp/a.csv" --every 10 --json >"$tmp/a.json" && ok || bad "simulate"
py 'import json,sys; d=json.load(open(sys.argv[1]))
keys="terminal_error_rms_m terminal_error_max_m terminal_error_rms_xyz_m pointing_error_rms_arcmin platform_offset_max_m sas_displacement_max_m leg_force_max_N leg_force_deviation_max_N cable_slack_steps diverged diverged_at_s workspace_violations provenance".split()
missing=[k for k in keys if k not in d]; assert not missing, missing
assert d["diverged"] is False and d["diverged_at_s"] is None and d["steps"] == 2000
assert d["provenance"]["preset"] == "paper" and len(d["provenance"]["model_hash"]) == 16' "$tmp/a.json" && ok || bad "summary keys"
head -1 "$tmp/a.csv" | grep -q '^# fss .* model_hash=' && ok || bad "CSV provenance"
hdr=$(awk '!/^#/ {print; exit}' "$tmp/a.csv")
grep -q '^t_s,xC_m,yC_m,zC_m,aC_rad,bC_rad,cC_rad,.*,ex_m,ey_m,ez_m,err_m,point_arcmin,ux_m,uy_m,uz_m,.*F1_N.*F6_N.*T1_N.*T6_N,sasfx_N,sasfy_N,sasfz_N,.*TA_Nm,TB_Nm,wind_N' <<<"$hdr" && ok || bad "CSV header: $hdr"
[ "$(grep -vc '^#' "$tmp/a.csv")" -eq 201 ] && ok || bad "--every 10 rows: $(grep -vc '^#' "$tmp/a.csv")"

# a diverged run is a result: exit 0, diverged true, complete outputs up to then
"$FSS_BIN" simulate --control kinematic --duration 200 --csv "$tmp/k.csv" --json >"$tmp/k.json" 2>"$tmp/k.err" && ok || bad "diverged run exit status"
grep -q "diverged at t = " "$tmp/k.err" && ok || bad "divergence warning"
py 'import json,sys; d=json.load(open(sys.argv[1])); assert d["diverged"] is True and 0 < d["diverged_at_s"] < 200' "$tmp/k.json" && ok || bad "diverged json"
last=$(tail -1 "$tmp/k.csv" | cut -d, -f1)
py "import sys; assert abs(float('$last') - $(py 'import json,sys; print(json.load(open(sys.argv[1]))["diverged_at_s"])' "$tmp/k.json")) < 0.011" && ok || bad "CSV ends at the divergence ($last)"

# a measured wind file replaces the generator: a constant force gives a deterministic run
printf 't_s,force_N\n0,1000\n100,1000\n' >"$tmp/w.csv"
"$FSS_BIN" simulate --duration 10 --wind "$tmp/w.csv" --json >"$tmp/w1.json" && ok || bad "--wind"
"$FSS_BIN" simulate --duration 10 --wind "$tmp/w.csv" --seed 7 --json >"$tmp/w2.json" && ok || bad "--wind seed 7"
py 'import json,sys; a,b=(json.load(open(p)) for p in sys.argv[1:3]); assert a["terminal_error_max_m"] == b["terminal_error_max_m"] > 0' "$tmp/w1.json" "$tmp/w2.json" && ok || bad "wind file independent of the seed"
printf 't_s,v_mps\n0,6\n100,6\n' >"$tmp/v.csv"
"$FSS_BIN" simulate --duration 5 --wind "$tmp/v.csv" >/dev/null && ok || bad "--wind with v_mps"
printf 't_s,force\n0,1\n' >"$tmp/bad1.csv"; expect_fail "t_s and force_N" "$FSS_BIN" simulate --duration 5 --wind "$tmp/bad1.csv"
printf 't_s,force_N\n0,1\n1,x\n' >"$tmp/bad2.csv"; expect_fail "line 3" "$FSS_BIN" simulate --duration 5 --wind "$tmp/bad2.csv"
printf 't_s,force_N\n0,1\n0,2\n' >"$tmp/bad3.csv"; expect_fail "must be greater" "$FSS_BIN" simulate --duration 5 --wind "$tmp/bad3.csv"

# an A-B rotator trajectory
printf 't_s,thetaA_rad,thetaB_rad\n0,0,0\n10,0.01,0.02\n' >"$tmp/ab.csv"
"$FSS_BIN" simulate --duration 10 --ab "$tmp/ab.csv" --json >"$tmp/ab.json" && ok || bad "--ab"
printf 't_s,thetaA_rad\n0,0\n' >"$tmp/ab2.csv"; expect_fail "thetaB_rad" "$FSS_BIN" simulate --duration 5 --ab "$tmp/ab2.csv"

# bad options; no half-written CSV
# a model with lumped cables is designed on with its chains condensed (docs/lqg.md, "Design model")
"$FSS_BIN" simulate --preset fast --control robust --duration 1 --stats-from 0 --json >"$tmp/fast_robust.json" 2>"$tmp/fast_robust.err" &&
  grep -q "control.kind=robust is designed on the design model's lumped cables condensed" "$tmp/fast_robust.err" && ok ||
  bad "robust designed on fast, with a note that its cables are condensed"
# with cable modes kept, the note says how many; more than the maximum is refused, naming the field
"$FSS_BIN" simulate --preset fast --control robust --set control.robust.design_cable_modes=6 --duration 1 --stats-from 0 \
  --json >"$tmp/fast_modes.json" 2>"$tmp/fast_modes.err" &&
  grep -q "condensed with 6 of their modes kept" "$tmp/fast_modes.err" && ok ||
  bad "robust designed on fast with 6 cable modes, with a note that says so"
expect_fail "control.robust.design_cable_modes" "$FSS_BIN" simulate --preset fast --control robust --set control.robust.design_cable_modes=37
expect_fail "--control 'magic': must be one of none|kinematic|dynamic|lqg|robust (the model field control.kind)" "$FSS_BIN" simulate --control magic
expect_fail "--gain-rot 'x'" "$FSS_BIN" sweep --gain-rot x
expect_fail "--every 0" "$FSS_BIN" simulate --every 0 --duration 1
expect_fail "cannot open" "$FSS_BIN" simulate --duration 1 --wind "$tmp/none.csv" --csv "$tmp/none_out.csv"
[ ! -e "$tmp/none_out.csv" ] && ! ls "$tmp"/none_out.csv.tmp.* >/dev/null 2>&1 && ok || bad "no output left after a failure"
expect_fail "the gain grid is the dynamic controller's" "$FSS_BIN" sweep --control lqg --gain-step 1 --duration 1
expect_fail "the wind-speed grid is for --control none|kinematic|lqg" "$FSS_BIN" sweep --v10-from 2 --duration 1
expect_fail "--v10-step must be > 0" "$FSS_BIN" sweep --control none --v10-step 0 --duration 1

# sweep over the mean wind (--control none|kinematic|lqg): each run is the fss simulate of its speed
# and seed (two paths: the sweep's field setter and --v10), statistics over the seeds
"$FSS_BIN" sweep --control none --v10-from 3 --v10-to 5 --v10-step 2 --seeds 2 --duration 10 --json --csv "$tmp/vn.csv" >"$tmp/vn.json" && ok || bad "sweep --control none over v10"
"$FSS_BIN" sweep --preset physical --control lqg --seeds 2 --duration 10 --json --csv "$tmp/vl.csv" >"$tmp/vl.json" && ok || bad "sweep --control lqg"
for v in 3 5; do for s in 1 2; do
  "$FSS_BIN" simulate --control none --v10 $v --seed $s --duration 10 --json >"$tmp/vn_${v}_$s.json" || bad "simulate v10 $v seed $s"
done; done
for s in 1 2; do "$FSS_BIN" simulate --preset physical --control lqg --seed $s --duration 10 --json >"$tmp/vl_$s.json" || bad "simulate lqg seed $s"; done
py 'import json, sys, csv, statistics as st
t = sys.argv[1]
def rows(p): return list(csv.DictReader(l for l in open(p) if not l.startswith("#")))
for name, pairs in (("vn", [(3, 1), (3, 2), (5, 1), (5, 2)]), ("vl", [(4, 1), (4, 2)])):
    d, r = json.load(open(f"{t}/{name}.json")), rows(f"{t}/{name}.csv")
    assert d["field"] == "wind.v10_mps" and d["values"] == sorted({float(v) for v, _ in pairs}), d["values"]
    for row, (v, s) in zip(r, pairs):
        one = json.load(open(f"{t}/{name}_{s}.json" if name == "vl" else f"{t}/{name}_{v}_{s}.json"))
        assert float(row["v10_mps"]) == v and int(row["seed"]) == s, row
        for k in ("terminal_error_rms_m", "pointing_error_rms_arcmin", "sas_displacement_max_m"):
            assert abs(float(row[k]) - one[k]) <= 1e-8 * abs(one[k]), (name, v, s, k, row[k], one[k])
    for i in range(len(d["values"])):
        e = [float(x["terminal_error_rms_m"]) for x in r[2 * i:2 * i + 2]]
        assert abs(d["terminal_error_rms_m_mean"][i] - st.mean(e)) <= 1e-8 * st.mean(e)
        assert abs(d["terminal_error_rms_m_worst"][i] - max(e)) <= 1e-8 * max(e)
        met = sum(float(x["terminal_error_rms_m"]) <= 0.010 and float(x["pointing_error_rms_arcmin"]) <= 8 for x in r[2 * i:2 * i + 2])
        assert d["requirements_met"][i] == met, (name, d["requirements_met"], met)
    assert all(d["closed_loop_stable"]), d["closed_loop_stable"]
assert json.load(open(f"{t}/vn.json"))["requirements_met"] == [0, 0]
assert json.load(open(f"{t}/vl.json"))["requirements_met"] == [2]
assert json.load(open(f"{t}/vl_1.json"))["closed_loop_stability"] == "not computed"' "$tmp" && ok || bad "sweep over v10 = simulate per run"

# sweep: keys, inclusive grid, identical for any --jobs
"$FSS_BIN" sweep --control dynamic --gain-from 0 --gain-to 3 --gain-step 1.5 --seeds 2 --duration 20 --jobs 1 --json >"$tmp/s1.json" && ok || bad "sweep"
"$FSS_BIN" sweep --control dynamic --gain-from 0 --gain-to 3 --gain-step 1.5 --seeds 2 --duration 20 --jobs 2 --json >"$tmp/s2.json" && ok || bad "sweep jobs 2"
py 'import json,sys; a,b=(json.load(open(p)) for p in sys.argv[1:3])
for k in "gains terminal_error_rms_m_mean terminal_error_rms_m_std diverged_count best_gain best_rms_m".split(): assert k in a, k
assert a["gains"] == [0.0, 1.5, 3.0], a["gains"]
drop=lambda d: {k: v for k, v in d.items() if k != "provenance" and not any(w in k for w in ("wall", "elapsed", "jobs", "ranks", "host"))}
assert drop(a) == drop(b)' "$tmp/s1.json" "$tmp/s2.json" && ok || bad "sweep keys / determinism"
cli_test_done test_sim_cli
