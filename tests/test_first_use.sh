#!/usr/bin/env bash
# What a new user meets first (the command line's conventions): a plan runs whole, a diverged run
# leads with it, sweep lines never print nan and say what is summed, one list of valid values,
# flags as JSON booleans, numbers in their shortest exact form, a derived cable diameter,
# did-you-mean for options, fss help COMMAND, fss plan naming what is missing.
set -uo pipefail
source "$(dirname "$0")/cli_test_lib.sh"
py() { python3 -c "$@"; }

# --- a plan runs whole unless --duration says otherwise, and the run says so ---
{
  echo "t_s,hour_angle_h,platform_x_m,platform_y_m,platform_z_m,platform_phi_x_rad,platform_phi_y_rad,platform_phi_z_rad,theta_a_rad,theta_b_rad,flag_statics"
  for i in 0 10 20 30 40 50 60 70; do py "t=$i; print('%g,0,10,%.6f,152,0.1,0,0,-0.1,0,0' % (t, -3.5 + 0.005 * t))"; done
} >"$tmp/plan.csv"
"$FSS_BIN" simulate --preset physical --set wind.area_m2=0 --path "$tmp/plan.csv" --json >"$tmp/p.json" 2>"$tmp/p.err" && ok || bad "simulate --path"
py 'import json,sys; d=json.load(open(sys.argv[1])); assert abs(d["t_end_s"] - 70) < 0.02, d["t_end_s"]' "$tmp/p.json" && ok || bad "the whole 70 s plan: $(grep t_end "$tmp/p.json")"
grep -q "the run covers the whole plan, 70 s" "$tmp/p.err" && ok || bad "says it covers the plan: $(cat "$tmp/p.err")"
"$FSS_BIN" simulate --preset physical --set wind.area_m2=0 --path "$tmp/plan.csv" --duration 20 >"$tmp/p2.out" 2>"$tmp/p2.err" && ok || bad "--path --duration 20"
grep -q "runs the first 20 s of the plan's 70 s" "$tmp/p2.err" && ok || bad "says it runs part: $(cat "$tmp/p2.err")"
grep -q "tracking the plan over 20 s of its 70 s" "$tmp/p2.out" && ok || bad "summary line: $(cat "$tmp/p2.out")"
echo '{"sim": {"duration_s": 30}}' >"$tmp/d30.json"
"$FSS_BIN" simulate --preset physical --model "$tmp/d30.json" --set wind.area_m2=0 --path "$tmp/plan.csv" --json >"$tmp/p3.json" 2>/dev/null &&
  py 'import json,sys; assert abs(json.load(open(sys.argv[1]))["t_end_s"] - 30) < 0.02' "$tmp/p3.json" && ok || bad "the model file's duration is kept"

# --- a diverged run's summary line leads with the divergence ---
"$FSS_BIN" simulate --control kinematic --duration 100 >"$tmp/k.out" 2>/dev/null && ok || bad "kinematic run"
grep -q '^DIVERGED at t = [0-9.]* s (.*); up to then: terminal error' "$tmp/k.out" && ok || bad "diverged summary: $(cat "$tmp/k.out")"
"$FSS_BIN" simulate --duration 5 >"$tmp/n.out" && grep -q '^terminal error' "$tmp/n.out" && ! grep -q DIVERGED "$tmp/n.out" && ok || bad "plain summary: $(cat "$tmp/n.out")"

# --- sweep lines: never nan, diverged runs counted apart, sums said ---
"$FSS_BIN" sweep --control kinematic --v10-from 4 --v10-to 6 --v10-step 2 --seeds 2 --duration 80 >"$tmp/s.out" 2>/dev/null && ok || bad "sweep (kinematic)"
! grep -qi nan "$tmp/s.out" && ok || bad "a nan in: $(cat "$tmp/s.out")"
grep -q "all 2 seed(s) diverged.*diverged 2/2" "$tmp/s.out" && ok || bad "diverged counted: $(cat "$tmp/s.out")"
"$FSS_BIN" sweep --preset physical --control lqg --v10-from 4 --seeds 2 --duration 10 >"$tmp/l.out" 2>/dev/null && ok || bad "sweep (lqg)"
grep -q "commands saturated [0-9]* steps (sum over the 2 seeds)" "$tmp/l.out" && grep -q "mean of 2 seed(s)" "$tmp/l.out" && ok || bad "sums said: $(cat "$tmp/l.out")"
"$FSS_BIN" sweep --gain-from 0 --gain-to 0 --duration 5 >"$tmp/g.out" && ! grep -qi nan "$tmp/g.out" && ok || bad "gain sweep line: $(cat "$tmp/g.out")"

# --- one list of valid values: help texts, messages and the field table agree ---
fields=$("$FSS_BIN" params --json | py 'import json,sys; print(json.load(sys.stdin)["control"]["kind"])')
want="none|kinematic|dynamic|lqg|robust" # the field table's names less "user" (the C API's)
"$FSS_BIN" simulate --help >"$tmp/sh.txt"; grep -q -- "--control NAME .*: $want \[model control.kind" "$tmp/sh.txt" && ok || bad "simulate --help lists $want"
"$FSS_BIN" stability --help >"$tmp/sh.txt"; grep -q -- "--control NAME .*: $want \[model control.kind" "$tmp/sh.txt" && ok || bad "stability --help lists $want"
expect_fail "must be one of $want" "$FSS_BIN" simulate --control lqr
expect_fail "must be one of $want" "$FSS_BIN" sweep --control lqr
expect_fail "must be one of $want (the model field control.kind) (user: a controller of your own" "$FSS_BIN" simulate --control user
expect_fail "the command line takes $want" "$FSS_BIN" simulate --set control.kind=user
"$FSS_BIN" sweep --help | grep -q -- "--control NAME .*none|kinematic|lqg|robust: a sweep over the mean wind .*\[dynamic, whatever the model's control.kind\]$" && ok || bad "sweep --help: $("$FSS_BIN" sweep --help | grep -- --control)"
! "$FSS_BIN" sweep --help | grep -- "--control NAME" | grep -q "paper default" && ok || bad "sweep --control shows a model default it does not use"
[ "$fields" = "none" ] && ok || bad "params control.kind: $fields"
expect_fail "must be one of perturbation|pretensioned" "$FSS_BIN" modes --convention taut

# --- flags are JSON booleans, in and out; the integers 0 and 1 are still read ---
"$FSS_BIN" params --preset physical --json >"$tmp/phys.json"
py 'import json,sys; d=json.load(open(sys.argv[1]))
for v in (d["wind"]["relative_velocity"], d["sensors"]["accel_specific_force"], d["sim"]["stop_at_limits"]):
    assert v is True, v' "$tmp/phys.json" && ok || bad "flags as true/false"
"$FSS_BIN" params --set wind.relative_velocity=true --json >"$tmp/t1.json" && grep -q '"relative_velocity": true' "$tmp/t1.json" && ok || bad "--set FLAG=true"
"$FSS_BIN" params --set wind.relative_velocity=1 --json >"$tmp/t2.json" && grep -q '"relative_velocity": true' "$tmp/t2.json" && ok || bad "--set FLAG=1"
echo '{"wind": {"relative_velocity": 1}, "sim": {"stop_at_limits": false}}' >"$tmp/flags.json"
"$FSS_BIN" params --model "$tmp/flags.json" --json | py 'import json,sys; d=json.load(sys.stdin); assert d["wind"]["relative_velocity"] is True and d["sim"]["stop_at_limits"] is False' && ok || bad "model file flags"
echo '{"sim": {"stop_at_limits": 2}}' >"$tmp/f2.json"
expect_fail "sim.stop_at_limits=2: expected true or false" "$FSS_BIN" params --model "$tmp/f2.json"
expect_fail 'expected true or false (1 or 0)' "$FSS_BIN" params --set sim.stop_at_limits=yes
# the model hash does not depend on how a flag is written
h1=$("$FSS_BIN" params --set wind.relative_velocity=1 --json | py 'import json,sys; print(json.load(sys.stdin)["provenance"]["model_hash"])')
h2=$("$FSS_BIN" params --set wind.relative_velocity=true --json | py 'import json,sys; print(json.load(sys.stdin)["provenance"]["model_hash"])')
[ -n "$h1" ] && [ "$h1" = "$h2" ] && ok || bad "hash $h1 vs $h2"

# --- numbers in the shortest form that reads back exactly (Python's repr is that form) ---
check_shortest='import re,sys
text = open(sys.argv[1]).read(); text = re.sub(r"\"(?:[^\"\\\\]|\\\\.)*\"", "\"\"", text)
bad = []
for tok in re.findall(r"-?\d+(?:\.\d+)?(?:[eE][-+]?\d+)?", text):
    if not re.search(r"[.eE]", tok): continue
    x = float(tok); digits = lambda s: len(re.sub(r"^0+", "", re.sub(r"[eE].*|[-.]", "", s)).rstrip("0") or "0")
    if float(tok) != x or digits(tok) > digits(repr(x)): bad.append((tok, repr(x)))
assert not bad, bad[:5]'
py "$check_shortest" "$tmp/phys.json" && ok || bad "params --json numbers"
! grep -q "0.23999999999999999\|1.0000000000000001e-5" "$tmp/phys.json" && ok || bad "the long forms are gone"
"$FSS_BIN" simulate --duration 5 --json >"$tmp/sim.json" && py "$check_shortest" "$tmp/sim.json" && ok || bad "simulate --json numbers"
"$FSS_BIN" params --model "$tmp/phys.json" --json | cmp -s - "$tmp/phys.json" && ok || bad "params --json reads back to the same text"

# --- the cable's diameter is derived from its area unless given ---
py 'import json,math,sys; d=json.load(open(sys.argv[1]))
assert d["cable"]["diameter_m"] == 0
assert abs(d["derived"]["cable_diameter_m"] - math.sqrt(4 * d["cable"]["area_m2"] / math.pi)) < 1e-15' "$tmp/phys.json" && ok || bad "derived diameter"
"$FSS_BIN" params --set cable.area_m2=2e-3 --json | py 'import json,math,sys; d=json.load(sys.stdin); assert abs(d["derived"]["cable_diameter_m"] - math.sqrt(8e-3 / math.pi)) < 1e-15' && ok || bad "diameter follows the area"
"$FSS_BIN" params --set cable.diameter_m=0.05 --json | py 'import json,sys; d=json.load(sys.stdin); assert d["derived"]["cable_diameter_m"] == 0.05' && ok || bad "a given diameter"

# --- did-you-mean, fss help COMMAND, fss plan names what is missing ---
expect_fail "did you mean --duration?" "$FSS_BIN" simulate --durration 5
expect_fail "did you mean --seeds?" "$FSS_BIN" sweep --seeeds 3
expect_fail "--set cable.model=VALUE" "$FSS_BIN" simulate --cable-model lumped
expect_fail "did you mean simulate?" "$FSS_BIN" simulat
"$FSS_BIN" help simulate >"$tmp/h1" && "$FSS_BIN" simulate --help >"$tmp/h2" && cmp -s "$tmp/h1" "$tmp/h2" && ok || bad "fss help simulate"
expect_fail "unknown command 'nope'" "$FSS_BIN" help nope
expect_fail "--ha-from-h and --ha-to-h missing" "$FSS_BIN" plan --dec-deg -10
expect_fail "--ha-to-h missing" "$FSS_BIN" plan --dec-deg -10 --ha-from-h -0.5
cli_test_done test_first_use
