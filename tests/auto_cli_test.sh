#!/usr/bin/env bash
# `octbench render --renderer auto` from the command line (issue 10): the
# calibration table and the choice on stdout, the stats JSON's "auto" block
# (every candidate timed, the chosen one their minimum, the rendered row the
# chosen renderer and L), --macro-levels restricting the candidates, and a
# bad --auto-frames refused. CPU only. Usage: auto_cli_test.sh path/to/octbench
set -u
bin=$1
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ml=builtin:marschner-lobb:24

check() {  # check "what" JSON expected_levels_csv
  local what=$1 json=$2 levels=$3
  if /usr/bin/python3 - "$json" "$levels" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
want_levels = sorted(int(x) for x in sys.argv[2].split(","))
a = j["auto"]
c = a["candidates"]
assert a["device"] == "cpu", a["device"]
assert a["frames"] == 2 and len(a["angles"]) == 2, a
assert sorted({x["macro_levels"] for x in c}) == want_levels, c
names = {x["renderer"] for x in c}
assert "reference" in names and "oracle" not in names and "march" not in names, names
# Every renderer without masks, those that read them optionally with them too (dda never, wide always: one each).
configs = {(x["renderer"], x["cell_masks"]) for x in c}
assert ("reference", "on") in configs and ("dda", "on") not in configs and ("wide", "off") not in configs, configs
assert len(c) == len(configs) * len(want_levels), len(c)
assert all(len(x["frame_ms"]) == 2 and x["mean_ms"] > 0 for x in c), c
best = min(c, key=lambda x: x["mean_ms"])
assert a["chosen_renderer"] == best["renderer"] and a["chosen_macro_levels"] == best["macro_levels"], (a, best)
assert a["chosen_cell_masks"] == best["cell_masks"], (a, best)
assert a["reason"].startswith(f"fastest of {len(c)} candidates over 2 frames on cpu"), a["reason"]
r = j["renderers"]
assert len(r) == 1 and r[0]["renderer"] == a["chosen_renderer"] and r[0]["macro_levels"] == a["chosen_macro_levels"], r
assert r[0]["spec"]["cell_masks"] == a["chosen_cell_masks"], r[0]["spec"]
PY
  then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi
}

if "$bin" render $ml --iso 0.5 --renderer auto --auto-frames 2 --size 64x48 --device cpu --threads 2 \
    --stats "$tmp/a.json" >"$tmp/out" 2>&1; then
  grep -q "auto: chose .* with [2-5]-level macro cells: fastest of" "$tmp/out" && grep -q "<- chosen" "$tmp/out" \
    && echo "ok: table and choice printed" || { echo "FAIL: no table/choice in:"; cat "$tmp/out"; fail=1; }
  check "auto over L 2..5" "$tmp/a.json" 2,3,4,5
else
  echo "FAIL: render --renderer auto:"; cat "$tmp/out"; fail=1
fi
if "$bin" render $ml --iso 0.5 --renderer auto --auto-frames 2 --size 64x48 --device cpu --threads 2 \
    --macro-levels 4 --stats "$tmp/b.json" >"$tmp/out" 2>&1; then
  check "--macro-levels 4 restricts auto" "$tmp/b.json" 4
else
  echo "FAIL: render --renderer auto --macro-levels 4:"; cat "$tmp/out"; fail=1
fi
if "$bin" render $ml --iso 0.5 --renderer auto --auto-frames 0 >"$tmp/out" 2>&1; then
  echo "FAIL: --auto-frames 0 accepted"; fail=1
else
  grep -q -- "--auto-frames" "$tmp/out" && echo "ok: --auto-frames 0 refused" \
    || { echo "FAIL: --auto-frames 0:"; cat "$tmp/out"; fail=1; }
fi
exit $fail
