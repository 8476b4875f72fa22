#!/usr/bin/env bash
# fss map: the positions lie on the focal sphere through the model's terminal, the zenith point
# equals fss modes / fss cables at the nominal pose, a position marked slack is one fss cables
# rejects (independently, through cable.nominal_position_m), terminal_rms equals fss simulate,
# CSV and JSON agree, bad input.
set -uo pipefail
source "$(dirname "$0")/cli_test_lib.sh"
PY=/usr/bin/python3

"$FSS_BIN" map --help | grep -q -- '--quantity' && ok || bad "map --help"
for mdl in straight catenary; do
  "$FSS_BIN" map --preset physical --cable-model $mdl --zenith-steps 4 --zenith-max-deg 30 --azimuth-steps 6 --json \
    --csv "$tmp/map_$mdl.csv" >"$tmp/map_$mdl.json" && ok || bad "map ($mdl)"
  "$FSS_BIN" modes --preset physical --set cable.model=$mdl --json >"$tmp/modes_$mdl.json" && ok || bad "modes ($mdl)"
  "$FSS_BIN" cables --preset physical --set cable.model=$mdl --json >"$tmp/cables_$mdl.json" && ok || bad "cables ($mdl)"
  $PY - "$tmp/map_$mdl.json" "$tmp/map_$mdl.csv" "$tmp/modes_$mdl.json" "$tmp/cables_$mdl.json" >"$tmp/slack_$mdl.txt" <<'PY' && ok || bad "map consistency ($mdl)"
import csv, json, math, sys
mp, md, cb = json.load(open(sys.argv[1])), json.load(open(sys.argv[3])), json.load(open(sys.argv[4]))
pts, c = mp["points"], mp["centre_m"]
assert c == [0, 0, 300] and abs(mp["focal_radius_m"] - 160.0) < 1e-9  # the terminal at [0, 0, 140] m
assert len(pts) == 1 + 3 * 6
for p in pts:
    assert abs(math.dist(p["terminal_m"], c) - 160.0) < 1e-9
    assert abs(p["terminal_m"][2] - (300 - 160 * math.cos(math.radians(p["zenith_deg"])))) < 1e-9
    assert abs(p["platform_m"][2] - p["terminal_m"][2] - 10.3) < 1e-9  # the terminal hangs 10.3 m below O_C
z0 = pts[0]
assert z0["zenith_deg"] == 0 and z0["feasible"] and not z0["slack"] and not z0["over_limit"]
for a, b in zip(z0["frequency_hz"], [m["frequency_hz"] for m in md["modes"]]):
    assert abs(a - b) < 1e-9 * b
for a, b in zip(z0["axis_stiffness"], md["axis_stiffness"]):
    assert abs(a - b) < 1e-9 * b
T = [x["tension_attach_N"] for x in cb["cables"]] + [x["tension_anchor_N"] for x in cb["cables"]]
assert abs(z0["tension_min_N"] - min(x["tension_attach_N"] for x in cb["cables"])) < 1e-6
assert abs(z0["tension_max_N"] - max(T)) < 1e-6
# the frequencies fall as the cabin moves off the zenith (the cables flatten on one side)
feas = [p for p in pts if p["feasible"] and p["zenith_deg"] > 0]
assert all(p["frequency_hz"][0] < z0["frequency_hz"][0] for p in feas)
rows = [r for r in csv.DictReader(l for l in open(sys.argv[2]) if not l.startswith("#"))]
assert len(rows) == len(pts)
for r, p in zip(rows, pts):
    assert int(r["slack"]) == p["slack"] and abs(float(r["zenith_deg"]) - p["zenith_deg"]) < 1e-6
    if p["feasible"]:
        assert abs(float(r["f1_hz"]) - p["frequency_hz"][0]) < 1e-8 * p["frequency_hz"][0]
sl = [p for p in pts if p["slack"] and not p["feasible"]]
assert sl, "no infeasible position at 30 deg"
print(",".join("%.12g" % v for v in sl[0]["platform_m"]))
PY
done
# an infeasible position of the straight map is one the model itself rejects
pos=$(cat "$tmp/slack_straight.txt")
expect_fail "would have to push" "$FSS_BIN" cables --preset physical --set "cable.nominal_position_m=[$pos]"
# terminal_rms at the zenith = fss simulate with the wind along X and along -X
"$FSS_BIN" map --preset physical --quantity terminal_rms --zenith-steps 1 --zenith-max-deg 0 --wind-azimuths 2 \
  --set sim.duration_s=20 --json >"$tmp/rms.json" && ok || bad "map terminal_rms"
"$FSS_BIN" simulate --preset physical --set sim.duration_s=20 --json >"$tmp/sx.json" && ok || bad "simulate +x"
"$FSS_BIN" simulate --preset physical --set sim.duration_s=20 --set 'wind.direction=[-1,0,0]' --json >"$tmp/smx.json" && ok || bad "simulate -x"
$PY - "$tmp/rms.json" "$tmp/sx.json" "$tmp/smx.json" <<'PY' && ok || bad "terminal_rms = simulate"
import json, sys
m, a, b = (json.load(open(f)) for f in sys.argv[1:4])
w = m["points"][0]["terminal_rms"]
assert [x["wind_azimuth_deg"] for x in w] == [0, 180]
assert abs(w[0]["terminal_rms_m"] - a["terminal_error_rms_m"]) < 1e-12 * a["terminal_error_rms_m"]
assert abs(w[1]["terminal_rms_m"] - b["terminal_error_rms_m"]) < 1e-9 * b["terminal_error_rms_m"]
PY
expect_fail "--quantity" "$FSS_BIN" map --quantity speed
expect_fail "--zenith-max-deg" "$FSS_BIN" map --zenith-max-deg 95
expect_fail "--centre" "$FSS_BIN" map --centre 0,0 --csv "$tmp/no.csv"
[ ! -e "$tmp/no.csv" ] && ok || bad "partial CSV"
expect_fail "--wind-azimuths" "$FSS_BIN" map --wind-azimuths 0
cli_test_done test_map_cli
