#!/usr/bin/env bash
# fss report --quick: every figure a valid PNG referenced by report.html (and
# every PNG referenced), summary.json with every required id, deterministic
# rows, clean failure on bad options and an unwritable --out, no temporary or
# half-finished files after an interrupted run.
set -uo pipefail
source "$(dirname "$0")/cli_test_lib.sh"
# Every experiment has landed: every required row must have a finite fss (0 relaxes it).
REQUIRE_ALL_FINITE=${REQUIRE_ALL_FINITE:-1}

# (LeakSanitizer's suppression of fontconfig's font cache: cli_test_lib.sh)

# --- the quick report ---
out="$tmp/r"
if "$FSS_BIN" report --quick --out "$out" 2>"$tmp/progress"; then ok; else bad "report --quick failed: $(cat "$tmp/progress")"; fi
grep -qE '^\[1/[0-9]+\] .* \.\.\. ' "$tmp/progress" && ok || bad "no progress lines on stderr"
[ -s "$out/report.html" ] && ok || bad "report.html missing"
[ -s "$out/summary.json" ] && ok || bad "summary.json missing"

# figures: referenced <-> present, each a non-empty PNG
python3 - "$out" <<'PY' && ok || bad "figures and report.html disagree"
import json, os, re, sys
d = sys.argv[1]
html = open(os.path.join(d, "report.html"), encoding="utf-8").read()
refs = set(re.findall(r'(?:src|href)="([^"#]+\.(?:png|svg))"', html))
pngs = {f for f in os.listdir(d) if f.endswith(".png")}
assert refs, "report.html references no figure"
for f in sorted(refs):
    p = os.path.join(d, f)
    assert os.path.isfile(p), f"{f} referenced but missing"
    data = open(p, "rb").read()
    assert len(data) > 1000, f"{f}: only {len(data)} bytes"
    if f.endswith(".png"):
        assert data[:8] == b"\x89PNG\r\n\x1a\n", f"{f}: not a PNG"
    else:
        assert data.lstrip()[:1] == b"<", f"{f}: not an SVG"
missing = pngs - refs
assert not missing, f"PNGs not referenced by report.html: {sorted(missing)}"
for name in ("fig05_mean_wind fig06_spectrum fig08_wind_force fig13_step_responses fig14_platform_offsets "
             "fig15_terminal_offsets fig17_kinematic_error fig18_kinematic_feedback fig19_kinematic_leg1 "
             "fig20_gain_sweep fig21_feedback_force fig22_terminal_errors fig23_leg_forces fig24_sas_motion "
             "seeds_spread presets_gain_sweep cables_focal_cap require_check study_cdf").split():
    assert name + ".png" in refs, f"{name}.png missing"
    assert name + ".svg" in refs, f"{name}.svg missing"
assert "Not yet implemented" not in html and "Failed:" not in html, "an experiment did not run"
# the figure list of the HTML, of summary.json and of the manifest are the files written
s = json.load(open(os.path.join(d, "summary.json")))
listed = [f["file"] for f in s["figures"]] + [f["svg"] for f in s["figures"] if f["svg"]]
imgs = re.findall(r'<img src="([^"]+)"', html)
assert sorted(imgs) == sorted(f["file"] for f in s["figures"]), (imgs, s["figures"])
on_disk = {f for f in os.listdir(d) if f.endswith((".png", ".svg"))}
assert sorted(listed) == sorted(on_disk), (sorted(listed), sorted(on_disk))
manifest = [l.split(" ", 3)[3] for l in open(os.path.join(d, ".fss-report-files")).read().splitlines() if not l.startswith("#")]
# the 3-D views (docs/view.md): listed in summary.json, linked from report.html, each an fss view page
views = {v["file"] for v in s.get("views", [])}
want = {"view_wind_vibration.html", "view_lqg.html", "view_tracking.html"} if os.environ.get("FSS_HAVE_VIEW", "ON") == "ON" else set()
assert views == want, views
for v in s["views"]:
    assert f'href="{v["file"]}"' in html and v["caption"] and f'id="{v["section"]}"' in html, v
    page = open(os.path.join(d, v["file"]), encoding="utf-8").read()
    assert 'id="fss-view-data"' in page and len(page) > 100000, v["file"]
assert set(manifest) == on_disk | views | {"summary.json", "report.html"}, manifest
for f in s["figures"]:
    assert f["caption"] and f["section"] and f'id="{f["section"]}"' in html, f
# every row that differs is explained in the differences section; no positional references
assert 'id=differences' in html
for r in s["rows"]:
    if r["status"] == "differs":
        assert f'id="why-{r["id"]}"' in html, r["id"]
for phrase in ("table below", "table above", "figure below", "figure above"):
    assert phrase not in html, phrase
for anchor in ("summary", "fig13", "fig14", "fig17", "fig20", "fig21", "seeds", "sensitivity", "presets", "cables",
               "study", "require"):
    assert f'href="#{anchor}"' in html and (f'id="{anchor}"' in html or f"id={anchor}>" in html), anchor
PY

# summary.json: schema, required ids, finite numbers where there is data
python3 - "$out/summary.json" "$REQUIRE_ALL_FINITE" <<'PY' && ok || bad "summary.json"
import json, math, sys
s = json.load(open(sys.argv[1]))
all_finite = sys.argv[2] == "1"
required = """mean_wind_operational mean_wind_survival freq_x freq_y freq_z freq_a freq_b freq_c
platform_offset_max terminal_offset_max kinematic_diverges best_gain best_rms sas_displacement_max
leg_force_max pointing_rms""".split()
assert s["preset"] == "paper", s["preset"]
assert isinstance(s["seeds"], int) and s["seeds"] >= 1
rows = {r["id"]: r for r in s["rows"]}
assert len(rows) == len(s["rows"]), "duplicate ids"
for i in required:
    assert i in rows, f"required id {i} missing"
keys = {"id", "section", "quantity", "unit", "paper", "compare", "tolerance", "fss", "fss_spread", "status", "rule",
        "note", "why"}
def status(r):
    """The status by the row's rule, recomputed from its fields alone."""
    v, p, c, tol = r["fss"], r["paper"], r["compare"], r["tolerance"]
    if v is None:
        return "not computed"
    if c == "none":
        return "no paper value"
    ok = {"relative": lambda: abs(v - p) <= tol * abs(p), "absolute": lambda: abs(v - p) <= tol,
          "same answer": lambda: v == p, "at most": lambda: v <= p, "at least": lambda: v >= p}[c]()
    return "match" if ok else "differs"
for r in s["rows"]:
    assert keys <= set(r), f"{r.get('id')}: keys {sorted(set(r))}"
    assert r["quantity"] and r["unit"] and r["note"] and r["rule"], r
    # the paper's value or bound is stored the same way for every row: a number (a bool for yes/no
    # rows) whenever the row is compared, null exactly when it is not
    c = r["compare"]
    assert c in ("relative", "absolute", "same answer", "at most", "at least", "none"), r
    if c == "none":
        assert r["paper"] is None and r["tolerance"] is None, r
    elif c == "same answer":
        assert isinstance(r["paper"], bool) and r["tolerance"] is None, r
    else:
        assert isinstance(r["paper"], (int, float)) and not isinstance(r["paper"], bool), r
        assert math.isfinite(r["paper"]), r
        assert (r["tolerance"] is not None) == (c in ("relative", "absolute")), r
    # a row matches only by its rule
    assert r["status"] == status(r), (r["id"], r["status"], status(r))
    # a row that differs says why; one that does not carries no explanation
    assert bool(r["why"]) == (r["status"] == "differs"), (r["id"], r["status"], r["why"])
    assert not r["why"] or r["why"].rstrip().endswith((".", ")")), ("a reason cut short", r["id"], r["why"])
    v = r["fss"]
    if v is None:
        assert not all_finite or r["id"] not in required, f"{r['id']}: fss null"
        assert "not yet implemented" in r["note"] or "not computed" in r["note"], r
        continue
    if isinstance(v, bool):
        continue
    assert isinstance(v, (int, float)) and math.isfinite(v), f"{r['id']}: fss {v!r}"
    assert r["fss_spread"] is None or math.isfinite(r["fss_spread"]), r
tables = {t["id"]: t for t in s["tables"]}
for i in ("modes", "best_gain_why", "seeds", "sensitivity", "presets", "require", "study"):
    assert i in tables and tables[i]["rows"], f"table {i} missing or empty"
    assert all(len(r) == len(tables[i]["columns"]) for r in tables[i]["rows"]), f"table {i}: ragged rows"
assert all(r["rule"] for r in s["rows"]), "a row without its comparison rule"
# physics that holds for any run length: Newton's third law makes the feedback force of the dynamic
# law -lambda m a (correlation -1); the ideal kinematic compensation keeps the terminal on target;
# the delayed one diverges; the stiffness rows are the load over the static offset (> 0)
assert rows["feedback_accel_corr"]["fss"] < -0.95, rows["feedback_accel_corr"]
assert rows["kinematic_ideal_rms"]["fss"] < 1e-6, rows["kinematic_ideal_rms"]
assert rows["kinematic_diverges"]["fss"] is True, rows["kinematic_diverges"]
assert rows["stiffness_translation_min"]["fss"] > 0 and rows["stiffness_rotation_min"]["fss"] > 0
# the step frequencies are those of the modes (within the 60 s record's resolution)
assert abs(rows["freq_b"]["fss"] - rows["freq_lowest"]["fss"]) < 0.01, (rows["freq_b"], rows["freq_lowest"])
# Eq. (2) checked independently: v10 (145/10)^0.16
for i, v10 in (("mean_wind_operational", 4), ("mean_wind_survival", 8)):
    want = v10 * 14.5 ** 0.16
    assert abs(rows[i]["fss"] - want) < 1e-9 * want, (i, rows[i]["fss"], want)
    assert rows[i]["status"] == "match", rows[i]
PY

# the report's numbers recomputed from runs of their own: its statistics from the per-run values of
# fss simulate (mean, standard deviation with n - 1 over seeds 1..N of the quick report's 30 s runs),
# its best gain as the argmin of the means of fss sweep over the quick grid (0..4 step 1, 2 seeds), its
# modes as fss modes' (a report that doubled a force, or took std with n, differs here)
N=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["seeds"])' "$out/summary.json")
for k in $(seq 1 "$N"); do
  "$FSS_BIN" simulate --duration 30 --seed "$k" --json >"$tmp/none$k.json" || bad "simulate seed $k"
done
"$FSS_BIN" sweep --gain-from 0 --gain-to 4 --gain-step 1 --seeds 2 --duration 30 --json >"$tmp/sweep.json" || bad "sweep"
g=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open(sys.argv[1]))["best_gain"])' "$tmp/sweep.json")
for k in $(seq 1 "$N"); do
  "$FSS_BIN" simulate --control dynamic --gain "$g" --duration 30 --seed "$k" --json >"$tmp/dyn$k.json" || bad "simulate --gain $g seed $k"
done
"$FSS_BIN" modes --json >"$tmp/modes.json" || bad "modes"
/usr/bin/python3 - "$out/summary.json" "$tmp" "$N" <<'PY' && ok || bad "the report's rows differ from fss simulate / sweep / modes run on their own"
import json, statistics, sys
s, d, N = json.load(open(sys.argv[1])), sys.argv[2], int(sys.argv[3])
rows = {r["id"]: r for r in s["rows"]}
near = lambda a, b, rel=1e-9: abs(a - b) <= rel * max(abs(a), abs(b))
def stat(prefix, key, scale):
    v = [json.load(open(f"{d}/{prefix}{k}.json"))[key] * scale for k in range(1, N + 1)]
    return statistics.fmean(v), (statistics.stdev(v) if N > 1 else None)
for rid, prefix, key, scale in (("terminal_rms_none", "none", "terminal_error_rms_m", 1e3),
                                ("platform_offset_max", "none", "platform_offset_max_m", 1e3),
                                ("terminal_offset_max", "none", "terminal_error_max_m", 1e3),
                                ("best_rms", "dyn", "terminal_error_rms_m", 1e3)):
    m, sd = stat(prefix, key, scale)
    r = rows[rid]
    assert near(r["fss"], m), (rid, r["fss"], "recomputed", m)
    assert (sd is None and r["fss_spread"] is None) or near(r["fss_spread"], sd), (rid, r["fss_spread"], "std (n - 1)", sd)
sw = json.load(open(f"{d}/sweep.json"))
means = [(m, g) for m, g, n in zip(sw["terminal_error_rms_m_mean"], sw["gains"], sw["diverged_count"]) if n == 0]
assert rows["best_gain"]["fss"] == min(means)[1] == sw["best_gain"], (rows["best_gain"]["fss"], min(means), sw["best_gain"])
modes = json.load(open(f"{d}/modes.json"))["modes"]
assert near(rows["freq_lowest"]["fss"], modes[0]["frequency_hz"], 1e-9), (rows["freq_lowest"]["fss"], modes[0])
t = {t["id"]: t for t in s["tables"]}["modes"]
for r, m in zip(t["rows"], modes):
    assert float(r[1]) == float(f"{m['frequency_hz']:.3g}") and r[3] == m["label"], (r, m["frequency_hz"], m["label"])
print(f"report rows = their own runs: terminal RMS {rows['terminal_rms_none']['fss']:.3f} ± "
      f"{rows['terminal_rms_none']['fss_spread']:.3f} mm over {N} seeds, best gain {rows['best_gain']['fss']}, "
      f"lowest mode {rows['freq_lowest']['fss']:.4f} Hz")
PY

# the study section: every controller on every plant, each once (none, the dynamic law, lqg, robust, robust with the
# right-model weights x nominal physical, nominal fast, the Monte Carlo around fast), and its Monte Carlo of lqg and
# robust = fss robustness run on its own (designed on physical, truth models around fast: the quick report's samples of
# 30 s from t = 0), and that of the right-model weights (examples/robust-right-model.json, designed on nominal fast)
if [ -z "${FSS_SANITIZED:-}" ]; then
  echo '{"preset": "fast"}' >"$tmp/F.json"
  echo '{"preset": "physical"}' >"$tmp/P.json"
  S=$(/usr/bin/python3 -c '
import json, sys
t = {t["id"]: t for t in json.load(open(sys.argv[1]))["tables"]}["study"]
print(t["rows"][2][2])' "$out/summary.json") || bad "the study table"
  for c in lqg robust; do
    "$FSS_BIN" robustness --model "$tmp/F.json" --design-model "$tmp/P.json" --control "$c" --uncertainty default \
      --samples "$S" --duration 30 --stats-from 0 --jobs 1 --json >"$tmp/mc_$c.json" 2>/dev/null || bad "robustness --control $c"
  done
  /usr/bin/python3 -c 'import json, sys; json.dump({"preset": "fast", "control": json.load(open(sys.argv[1]))["control"]},
    open(sys.argv[2], "w"))' "$FSS_SOURCE_DIR/examples/robust-right-model.json" "$tmp/FR.json"
  "$FSS_BIN" robustness --model "$tmp/FR.json" --design-model "$tmp/FR.json" --control robust --uncertainty default \
    --samples "$S" --duration 30 --stats-from 0 --jobs 1 --json >"$tmp/mc_right.json" 2>/dev/null || bad "robustness, right-model weights"
  /usr/bin/python3 - "$out/summary.json" "$tmp" <<'PY' && ok || bad "the study section's Monte Carlo differs from fss robustness run on its own"
import json, sys
s, d = json.load(open(sys.argv[1])), sys.argv[2]
t = {t["id"]: t for t in s["tables"]}["study"]
col = {c: i for i, c in enumerate(t["columns"])}
ctl = [r[0] for r in t["rows"]]
assert len(t["rows"]) == 15 and len(set(ctl)) == 5 and all(ctl.count(c) == 3 for c in set(ctl)), ctl
assert all(len(r) == len(t["columns"]) for r in t["rows"]), "ragged rows"
rows = {r["id"]: r for r in s["rows"]}
for c, name in (("lqg", "lqg"), ("robust", "robust"), ("right", "robust, right-model weights")):
    r = [r for r in t["rows"] if r[0] == name and r[1].startswith("Monte Carlo")]
    assert len(r) == 1, (c, r)
    r = r[0]
    j = json.load(open(f"{d}/mc_{c}.json"))
    mm = lambda v: "diverged" if v is None else "%.3g" % (v * 1e3)
    am = lambda v: "diverged" if v is None else "%.3g" % v
    te, pe = j["terminal_error_rms_m"], j["pointing_error_rms_arcmin"]
    three = lambda q, f: "diverged" if q["median"] is None else " / ".join(f(q[k]) for k in ("median", "p95", "worst"))
    want = {"runs": str(j["runs"]), "requirements met": "%d (%.0f %%)" % (j["met"], 100.0 * j["met"] / j["runs"]),
            "diverged": str(j["diverged"]), "terminal RMS median / 95th percentile / worst (mm)": three(te, mm),
            "pointing RMS median / 95th percentile / worst (arcmin)": three(pe, am)}
    for k, v in want.items():
        assert r[col[k]] == v, (c, k, r[col[k]], "fss robustness:", v)
    if c == "right":
        continue  # (no summary rows of its own)
    assert rows[f"study_{c}_met_fraction"]["fss"] == j["met_fraction"], (rows[f"study_{c}_met_fraction"], j["met_fraction"])
    if te["median"] is not None:
        assert abs(rows[f"study_{c}_terminal_median"]["fss"] - te["median"] * 1e3) <= 1e-9 * te["median"] * 1e3
print("study: the Monte Carlo of lqg, robust and the right-model weights = fss robustness's")
PY
fi

# the docs' slow blocks (the full report's tables and numbers, docs-gen) still run on a report: every
# command finds its table, row and column, and each table's header is the docs' (the numbers of a
# quick report differ; test_docs_report compares those with a full report)
"$FSS_SOURCE_DIR/scripts/docs-gen" --shape --slow-only --report-dir "$out" >"$tmp/shape.out" 2>&1 && ok ||
  bad "the docs' slow blocks on the quick report: $(cat "$tmp/shape.out")"

# no temporary files left behind
left=$(find "$out" -name '*.tmp.*' -o -name '*.part' | head -3)
[ -z "$left" ] && ok || bad "temporary files left: $left"

# Under the sanitizers (FSS_SANITIZED, CI's second pass) the checks of results rather than of memory
# -- thread determinism and the progress watchdog -- are left to the Release pass: each extra report
# costs minutes there. The rerun into the same directory and the physical preset still run.
san=${FSS_SANITIZED:-}
# ... and the reruns there skip the four sections that dominate a sanitized run (lqg design, the
# stability maps, both presets, and the truth plant's lumped runs, also in the study's Monte Carlo:
# minutes under ASan); the first
# report above ran them under ASan.
light=()
if [ -n "$san" ]; then
  keys=$("$FSS_BIN" report --only nope --out "$tmp/x" 2>&1 | sed -n 's/.*(one of \(.*\))$/\1/p' | tr -d ' ')
  light=(--only "$(tr , '\n' <<<"$keys" | grep -vxE 'controllers|stability|fast|study' | paste -sd, -)")
  [ -n "$keys" ] && [ "${light[1]}" != "$keys" ] && ok || bad "the experiment keys from the --only message: '$keys'"
fi
# deterministic: the same rows with one thread and several, also re-using the directory
# (one seed keeps these runs short)
if [ -z "$san" ]; then
"$FSS_BIN" report --quick --seeds 1 --jobs 1 --no-svg --out "$tmp/j1" 2>/dev/null && ok || bad "report --jobs 1"
fi
# a file the manifest names but the report did not leave as it is (here: never wrote) must survive the rerun
echo mine >"$out/notes.txt"; echo "1 1 1 notes.txt" >>"$out/.fss-report-files"
"$FSS_BIN" report --quick --seeds 1 --jobs 3 --no-svg "${light[@]}" --out "$out" 2>/dev/null && ok || bad "report --jobs 3 (rerun)"
if [ -z "$san" ]; then
python3 - "$tmp/j1/summary.json" "$out/summary.json" <<'PY' && ok || bad "rows differ between --jobs 1 and --jobs 3"
import json, sys
a, b = (json.load(open(p))["rows"] for p in sys.argv[1:3])
assert a == b
PY
fi
# the other preset
"$FSS_BIN" report --quick --seeds 1 --preset physical --no-svg "${light[@]}" --out "$tmp/phys" 2>/dev/null && ok || bad "report --preset physical"
python3 -c 'import json,sys; assert json.load(open(sys.argv[1]))["preset"] == "physical"' "$tmp/phys/summary.json" \
  && ok || bad "summary.json of --preset physical"
# the rerun without SVG removed the previous run's SVGs
[ -z "$(find "$out" -name '*.svg')" ] && ok || bad "stale SVG files after a rerun with --no-svg"
[ "$(cat "$out/notes.txt" 2>/dev/null)" = mine ] && ok || bad "the rerun deleted a file it had not written (notes.txt)"

# --- progress in a log: a line at least every FSS_REPORT_PROGRESS_S while an experiment runs,
# one run counter per experiment (the default interval is 10 s; 0.3 s here) ---
[ -z "$san" ] && { FSS_REPORT_PROGRESS_S=0.3 python3 - "$FSS_BIN" "$tmp/prog" <<'PY2' && ok || bad "progress lines in a log"; }
import re, subprocess, sys, time
p = subprocess.Popen([sys.argv[1], "report", "--quick", "--seeds", "1", "--no-svg", "--out", sys.argv[2]],
                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
import os
chunks, last, gaps = [], time.monotonic(), []
while True:
    b = os.read(p.stderr.fileno(), 4096)
    if not b:
        break
    now = time.monotonic()
    gaps.append(now - last)
    last = now
    chunks.append(b.decode())
assert p.wait() == 0
text = "".join(chunks)
lines = text.splitlines()
# every experiment starts with its "[k/n] title (ref) ... " line and ends with its time
starts = [l for l in lines if re.match(r"^\[\d+/\d+\] .* \.\.\. ", l)]
assert len(starts) >= 12, text
counters = [l for l in lines if re.match(r"^\[\d+/\d+\] (\d+/\d+ runs|running), \d+ s$", l)]
assert counters, "no counter line: " + text
# the counter of one experiment never goes back
last_by_exp = {}
for l in counters:
    m = re.match(r"^\[(\d+)/\d+\] (\d+)/(\d+) runs", l)
    if m:
        k, d = m.group(1), int(m.group(2))
        assert d >= last_by_exp.get(k, 0), l
        last_by_exp[k] = d
# generous against a loaded machine: the watchdog prints every 0.3 s (Release only: see above)
bound = 3.0
assert max(gaps) < bound, f"{max(gaps):.1f} s without a progress line"
PY2

# --- --only: the chosen sections run, the others are listed as skipped ---
if "$FSS_BIN" report --quick --seeds 1 --no-svg --only fig05,fig13 --out "$tmp/only" 2>"$tmp/only.err"; then ok; else bad "report --only failed: $(cat "$tmp/only.err")"; fi
grep -q 'skipped (--only)' "$tmp/only.err" && ok || bad "--only: no skipped experiment in the progress"
python3 - "$tmp/only" <<'PY2' && ok || bad "--only: summary.json / report.html"
import json, os, sys
d = sys.argv[1]
s = json.load(open(os.path.join(d, "summary.json")))
rows = {r["id"]: r for r in s["rows"]}
assert rows["freq_x"]["fss"] is not None and rows["mean_wind_operational"]["fss"] is not None
assert rows["best_gain"]["fss"] is None and "skipped" in rows["best_gain"]["note"], rows["best_gain"]
html = open(os.path.join(d, "report.html")).read()
assert "Skipped in this run" in html
assert not [f for f in os.listdir(d) if f.startswith("fig20")], "a skipped section wrote its figure"
PY2
expect_fail "--only 'fig05,nope': 'nope' is not an experiment" "$FSS_BIN" report --only fig05,nope --out "$tmp/x"

# --- bad input ---
expect_fail "unknown option '--bogus'" "$FSS_BIN" report --bogus
expect_fail "--seeds 0: must be 1..1000" "$FSS_BIN" report --seeds 0 --out "$tmp/x"
expect_fail "--jobs 999: must be 1..256" "$FSS_BIN" report --jobs 999 --out "$tmp/x"
expect_fail "--preset 'nope'" "$FSS_BIN" report --preset nope --out "$tmp/x"
expect_fail "expected an integer" "$FSS_BIN" report --seeds two --out "$tmp/x"
[ ! -e "$tmp/x" ] && ok || bad "a rejected command created its output directory"
touch "$tmp/afile"
expect_fail "--out '$tmp/afile/sub': cannot create the directory" "$FSS_BIN" report --quick --out "$tmp/afile/sub"
expect_fail "--out '$tmp/afile': exists and is not a directory" "$FSS_BIN" report --quick --out "$tmp/afile"
expect_fail "--out '/proc/fss-report': cannot create the directory" "$FSS_BIN" report --quick --out /proc/fss-report

# --- interrupted: never a finished-looking report with missing parts, never temporary files, the
# previous report untouched. SIGTERM goes once the report has begun experiment K (its progress line):
# into a fresh directory (it exists by then: created before the first experiment) and into one that
# holds the complete report above ---
cp -r "$out" "$tmp/prev"
/usr/bin/python3 - "$tmp/prev" >"$tmp/prev.sums" <<'PY'
import hashlib, os, sys
for f in sorted(os.listdir(sys.argv[1])):
    p = os.path.join(sys.argv[1], f)
    if os.path.isfile(p):
        print(f, hashlib.sha256(open(p, "rb").read()).hexdigest())
PY
interrupt() { # interrupt DIR K: run the quick report into DIR, SIGTERM when experiment K has begun
  FSS_REPORT_PROGRESS_S=0.1 /usr/bin/python3 - "$FSS_BIN" "$1" "$2" <<'PY'
import os, re, signal, subprocess, sys
p = subprocess.Popen([sys.argv[1], "report", "--quick", "--no-svg", "--out", sys.argv[2]],
                     stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
k = int(sys.argv[3])
for line in p.stderr:
    m = re.match(r"^\[(\d+)/\d+\]", line)
    if m and int(m.group(1)) >= k:
        p.send_signal(signal.SIGTERM)
        break
else:
    sys.exit("the report finished before experiment %d began" % k)
p.stderr.read()
rc = p.wait()
sys.exit(0 if rc != 0 else "an interrupted report exited 0")
PY
}
for k in 2 9; do
  d="$tmp/int$k"
  interrupt "$d" "$k" && ok || bad "the report interrupted at experiment $k"
  [ -d "$d" ] && ok || bad "the report interrupted at experiment $k: no output directory (it was never tested)"
  [ -z "$(find "$d" -name '*.tmp.*' -o -name '*.part')" ] && ok || bad "interrupted at $k: temporary files left: $(ls -A "$d")"
  [ ! -e "$d/report.html" ] && [ ! -e "$d/summary.json" ] && ok || bad "interrupted at $k: a report was written: $(ls -A "$d")"
  d="$tmp/prev$k"
  cp -r "$tmp/prev" "$d"
  interrupt "$d" "$k" && ok || bad "the report into a previous one interrupted at experiment $k"
  [ -z "$(find "$d" -name '*.tmp.*' -o -name '*.part')" ] && ok || bad "interrupted at $k over a report: temporary files left"
  /usr/bin/python3 - "$d" <<'PY' | cmp -s - "$tmp/prev.sums" && ok || bad "interrupted at $k: the previous report was changed"
import hashlib, os, sys
for f in sorted(os.listdir(sys.argv[1])):
    p = os.path.join(sys.argv[1], f)
    if os.path.isfile(p):
        print(f, hashlib.sha256(open(p, "rb").read()).hexdigest())
PY
done

cli_test_done test_report
