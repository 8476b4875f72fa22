#!/usr/bin/env bash
# fss id: columns, physics checks that need no reference numbers, bad input, atomic output.
set -uo pipefail
source "$(dirname "$0")/cli_test_lib.sh"

H='t_s,px_m,py_m,pz_m,vx_mps,vy_mps,vz_mps,ax_mps2,ay_mps2,az_mps2,psi_rad,theta_rad,phi_rad,wx_radps,wy_radps,wz_radps,ex_radps2,ey_radps2,ez_radps2'
NOM='0,0,-3.3,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0'

"$FSS_BIN" id --help | grep -q 'thetaA_radps2' && ok || bad "id --help lists the optional columns"
"$FSS_BIN" params --json >"$tmp/model.json" || bad "params --json"

# 1. static initial pose; 2. free fall of the cable platform (everything weightless);
# 3. the same static pose with the optional columns present and zero
{ echo "# a comment line"; echo "$H"; echo "0,$NOM"; } >"$tmp/static.csv"
{ echo "$H,azC_mps2"; echo "0,$NOM,-9.80664"; } >"$tmp/fall.csv"
{ echo "$H,thetaA_rad,thetaB_rad,xC_m,aC_rad"; echo "0,$NOM,0,0,0,0"; } >"$tmp/opt.csv"
for c in static fall opt; do
  "$FSS_BIN" id --trajectory "$tmp/$c.csv" --csv "$tmp/$c.out" 2>"$tmp/err" && ok || bad "id $c: $(cat "$tmp/err")"
done
head -1 "$tmp/static.out" | grep -q '^# fss .*model_hash=' && ok || bad "provenance comment line"
python3 - "$tmp/model.json" "$tmp/static.out" "$tmp/fall.out" "$tmp/opt.out" <<'PY' && ok || bad "id physics checks"
import csv, json, sys
model = json.load(open(sys.argv[1]))
def rows(p):
    lines = [l for l in open(p) if not l.startswith('#')]
    return list(csv.DictReader(lines))
st, fall, opt = rows(sys.argv[2])[0], rows(sys.argv[3])[0], rows(sys.argv[4])[0]
cols = ["t_s"] + [f"L{i}_m" for i in range(1, 7)] + [f"F{i}_N" for i in range(1, 7)] + \
       ["cabx_N", "caby_N", "cabz_N", "cabmx_Nm", "cabmy_Nm", "cabmz_Nm", "TA_Nm", "TB_Nm"]
assert list(st.keys())[:len(cols)] == cols, list(st.keys())
g = -model["gravity_mps2"][2]
d = model["derived"]
# the cabin without the cable platform hangs from it: its weight, moment of its mass centre about O_C
m_cab = d["cabin_mass_kg"] - model["cabin"]["platform"]["mass_kg"]
com = [(d["cabin_mass_kg"] * d["cabin_com_m"][j] - model["cabin"]["platform"]["mass_kg"] * model["cabin"]["platform"]["com_m"][j]) / m_cab for j in range(3)]
W = m_cab * g
assert abs(float(st["cabz_N"]) + W) < 1e-9 * W, (st["cabz_N"], W)
# moment of the weight about O_C: com x (0, 0, -W)
assert abs(float(st["cabmx_Nm"]) - (-com[1] * W)) < 1e-6 * W, st["cabmx_Nm"]
assert abs(float(st["cabmy_Nm"]) - (com[0] * W)) < 1e-6 * W, st["cabmy_Nm"]
for i in range(6):
    assert abs(float(st[f"L{i+1}_m"]) - d["leg_length0_m"][i]) < 1e-9
    assert float(st[f"F{i+1}_N"]) < 0                     # hanging SAS: legs in tension
    assert abs(float(fall[f"F{i+1}_N"])) < 1e-6            # free fall: weightless
    assert float(opt[f"F{i+1}_N"]) == float(st[f"F{i+1}_N"])
for k in ["cabx_N", "caby_N", "cabz_N", "cabmx_Nm", "cabmy_Nm", "cabmz_Nm", "TA_Nm", "TB_Nm"]:
    assert abs(float(fall[k])) < 1e-6, (k, fall[k])
# the paper's F_B is the platform's force on the framework: minus the cabin's force on the platform
assert abs(float(st["FBz_N"]) - W) < 1e-9 * W
PY
# standard output carries the same result as --csv
"$FSS_BIN" id --trajectory "$tmp/static.csv" >"$tmp/stdout.out" && cmp -s "$tmp/stdout.out" "$tmp/static.out" && ok || bad "stdout == --csv"

# bad input: rows reported with their numbers, nothing written
{ echo "$H"; echo "0,$NOM"; echo "1,0.3,0,-3.3,0,0,0,0,0,0,0,0,0,0,0,0,0,0,0";
  echo "2,0,0,-3.3,0,0,0,0,0,0,0,0,0,0,inf,0,0,0,0"; echo "3,0,0"; echo "4,0,0,-3.3,0,0,0,0,0,0,0,0,0.6,0,0,0,0,0,0"; } >"$tmp/bad.csv"
expect_fail 'row 2 (line 3): outside the SAS workspace' "$FSS_BIN" id --trajectory "$tmp/bad.csv" --csv "$tmp/bad.out"
grep -qF "row 3 (line 4): column 'wy_radps' = 'inf'" "$tmp/err" && ok || bad "non-finite row reported: $(cat "$tmp/err")"
grep -qF "row 4 (line 5): 3 fields, the header has 19" "$tmp/err" && ok || bad "short row reported"
grep -qF "row 5 (line 6): outside the SAS workspace: leg" "$tmp/err" && ok || bad "stroke row reported"
grep -qF "4 of 5 rows bad; no output written" "$tmp/err" && ok || bad "summary line"
[ ! -e "$tmp/bad.out" ] && [ -z "$(ls "$tmp" | grep 'bad.out.tmp')" ] && ok || bad "no (partial) output file"
expect_fail 'row 2 (line 3)' "$FSS_BIN" id --trajectory "$tmp/bad.csv"
[ ! -s "$tmp/out" ] && ok || bad "nothing on stdout after bad rows"
# singular SAS: all platform points at one place
python3 -c 'import json; print(json.dumps({"sas": {"platform_points_m": [[0, 0, 0.504]] * 6}}))' >"$tmp/sing.json"
expect_fail 'row 1 (line 3): singular SAS pose' "$FSS_BIN" id --model "$tmp/sing.json" --trajectory "$tmp/static.csv"
{ echo "${H/,vx_mps/}"; } >"$tmp/miss.csv";     expect_fail "missing required column 'vx_mps'" "$FSS_BIN" id --trajectory "$tmp/miss.csv"
{ echo "$H,zz_m"; echo "0,$NOM,1"; } >"$tmp/unk.csv"; expect_fail "unknown column 'zz_m'" "$FSS_BIN" id --trajectory "$tmp/unk.csv"
{ echo "$H,t_s"; echo "0,$NOM,0"; } >"$tmp/dup.csv";  expect_fail "duplicate column 't_s'" "$FSS_BIN" id --trajectory "$tmp/dup.csv"
{ echo "$H"; } >"$tmp/empty.csv";                expect_fail "no data rows" "$FSS_BIN" id --trajectory "$tmp/empty.csv"
expect_fail "cannot open" "$FSS_BIN" id --trajectory "$tmp/none.csv"
expect_fail "--trajectory FILE is required" "$FSS_BIN" id
cli_test_done test_cabin_cli
