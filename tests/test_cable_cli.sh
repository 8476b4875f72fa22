#!/usr/bin/env bash
# fss modes and fss step: output formats, consistency between them, bad input, atomic files.
set -uo pipefail
source "$(dirname "$0")/cli_test_lib.sh"

"$FSS_BIN" modes --help | grep -q -- '--json' && ok || bad "modes --help"
"$FSS_BIN" step --help | grep -q -- '--axis' && ok || bad "step --help"

for preset in paper physical; do
  "$FSS_BIN" modes --preset "$preset" --json >"$tmp/modes_$preset.json" && ok || bad "modes --json ($preset)"
  "$FSS_BIN" step --preset "$preset" --axis z --csv "$tmp/step_$preset.csv" --json >"$tmp/step_$preset.json" && ok || bad "step ($preset)"
  # modes: six modes, ascending, unit modal mass, K u = w^2 M u (independent check of shapes and frequencies),
  # symmetric matrices; step: frequency of a mode, static offset = (K^-1 w)_z from the modes' K
  python3 - "$tmp/modes_$preset.json" "$tmp/step_$preset.json" "$tmp/step_$preset.csv" "$preset" <<'PY' && ok || bad "modes/step consistency ($preset)"
import json, math, sys
md, st = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
K, M, C = md["stiffness_matrix"], md["mass_matrix"], md["damping_matrix"]
assert len(md["modes"]) == 6 and all(len(r) == 6 for A in (K, M, C) for r in A)
assert md["provenance"]["preset"] == sys.argv[4]
mv = lambda A, x: [sum(A[i][j] * x[j] for j in range(6)) for i in range(6)]
f = [m["frequency_hz"] for m in md["modes"]]
assert f == sorted(f) and f[0] > 0.05 and f[-1] < 5, f
for i in range(6):
    for j in range(6):
        assert abs(M[i][j] - M[j][i]) <= 1e-9 * abs(M[i][i] * M[j][j]) ** 0.5
        assert abs(K[i][j] - K[j][i]) <= 1e-6 * abs(K[i][i] * K[j][j]) ** 0.5
for m in md["modes"]:
    u = m["shape"]
    assert m["dominant"] in "xyzabc" and len(u) == 6 and 0 < m["damping_ratio"] < 0.01
    assert abs(sum(a * b for a, b in zip(u, mv(M, u))) - 1) < 1e-9
    w2 = (2 * math.pi * m["natural_frequency_hz"]) ** 2
    Ku, Mu = mv(K, u), mv(M, u)
    res = math.sqrt(sum((a - w2 * b) ** 2 for a, b in zip(Ku, Mu))) / math.sqrt(sum(a * a for a in Ku))
    assert res < 1e-2, res
    e = [M[i][i] * u[i] ** 2 for i in range(6)]
    assert "xyzabc"[e.index(max(e))] == m["dominant"]
# step along z: a mode's frequency within 1 %, offset = 500 (K^-1)_zz within 0.3 %
assert st["axis"] == "z" and st["static_offset_unit"] == "m" and st["stiffness_unit"] == "N/m"
assert min(abs(st["frequency_hz"] / x - 1) for x in f) < 0.01
# (K^-1)_zz by Gauss-Jordan on K e_z
A = [row[:] + [1.0 if i == 2 else 0.0] for i, row in enumerate(K)]
for c in range(6):
    p = max(range(c, 6), key=lambda r: abs(A[r][c])); A[c], A[p] = A[p], A[c]
    for r in range(6):
        if r != c:
            fct = A[r][c] / A[c][c]
            A[r] = [a - fct * b for a, b in zip(A[r], A[c])]
q = [A[i][6] / A[i][i] for i in range(6)]
assert abs(st["static_offset"] / (500 * q[2]) - 1) < 3e-3, (st["static_offset"], 500 * q[2])
assert abs(st["stiffness"] * st["static_offset"] - 500) < 1e-6
# CSV: provenance, header, one row per step, offsets from the nominal pose starting at 0
lines = open(sys.argv[3]).read().splitlines()
assert lines[0].startswith("# fss ") and "model_hash=" in lines[0]
hdr = [l for l in lines if not l.startswith("#")]
assert hdr[0] == "t_s,x_m,y_m,z_m,a_rad,b_rad,c_rad", hdr[0]
rows = [list(map(float, l.split(","))) for l in hdr[1:]]
assert len(rows) == st["samples"] == 12001 and rows[0][1:] == [0.0] * 6 and abs(rows[-1][0] - 120) < 1e-9
zmax = max(r[3] for r in rows)
assert 1.5 * st["static_offset"] < zmax < 2.1 * st["static_offset"]  # a lightly damped step overshoots to ~2x
PY
done

# the printed platform equation changes the rocking modes, not the vertical one
"$FSS_BIN" modes --equation printed --json >"$tmp/printed.json" && ok || bad "modes --equation printed"
python3 - "$tmp/modes_paper.json" "$tmp/printed.json" <<'PY' && ok || bad "printed vs complete"
import json, sys
a, b = (json.load(open(p)) for p in sys.argv[1:3])
fa = [m["frequency_hz"] for m in a["modes"]]; fb = [m["frequency_hz"] for m in b["modes"]]
za = [m["frequency_hz"] for m in a["modes"] if m["dominant"] == "z"][0]
zb = [m["frequency_hz"] for m in b["modes"] if m["dominant"] == "z"][0]
assert abs(za / zb - 1) < 1e-3 and fb[0] < 0.95 * fa[0] and b["platform_equation"] == "printed"
assert b["mass_matrix"][0][4] == 0 and a["mass_matrix"][0][4] != 0  # the force row lacks m eps x c
PY

# bad input: clear messages, non-zero exit, no file written
expect_fail "--axis is required" "$FSS_BIN" step
expect_fail "--axis 'q': must be x|y|z|a|b|c" "$FSS_BIN" step --axis q --csv "$tmp/bad1.csv"
[ ! -e "$tmp/bad1.csv" ] && ok || bad "file written on bad --axis"
expect_fail "--magnitude 0: must be non-zero" "$FSS_BIN" step --axis x --magnitude 0
expect_fail "--duration -5: must be > 0" "$FSS_BIN" step --axis x --duration -5
expect_fail "expected a finite number" "$FSS_BIN" step --axis x --duration abc
expect_fail "--duration 0.1: must be between 64 steps" "$FSS_BIN" step --axis x --duration 0.1 --csv "$tmp/bad2.csv"
[ ! -e "$tmp/bad2.csv" ] && ok || bad "file written on bad --duration"
expect_fail "cable.convention" "$FSS_BIN" modes --convention taut
expect_fail "cannot write" "$FSS_BIN" step --axis x --duration 2 --csv "$tmp/no/such/dir/x.csv"
ls "$tmp"/no 2>/dev/null | grep -q . && bad "partial output left" || ok
# a nominal pose the pretensioned cables cannot hold is rejected, naming the field
expect_fail "cable.nominal_position_m" "$FSS_BIN" modes --preset physical --set cable.nominal_position_m=280,0,150.3
# deterministic: the same command gives the same bytes
"$FSS_BIN" step --axis c --duration 10 --csv "$tmp/c1.csv" >/dev/null && "$FSS_BIN" step --axis c --duration 10 --csv "$tmp/c2.csv" >/dev/null
cmp -s "$tmp/c1.csv" "$tmp/c2.csv" && ok || bad "step output not deterministic"
cli_test_done test_cable_cli
