#!/usr/bin/env bash
# `octbench steps` (the warp model's input, analysis/warp_model.py): the file's
# header and one well-formed line per pixel; the exactness the model relies
# on: every exact traversal's cells (E/N) per pixel are the reference's, and
# the dda's non-empty cells are the reference's too (a non-empty cell lies in
# a non-empty macro cell); the warp model reads the files; bad renderers are
# refused; with --cell-masks on the same steps, E stepped over unread as e; `octbench probe`'s input
# refusals. CPU only. Usage: steps_cli_test.sh path/to/octbench path/to/warp_model.py
set -u
bin=$1 model=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
ml=builtin:marschner-lobb:24
for r in reference dda fullstack parentstore skipstore stackless; do
  "$bin" steps $ml --iso 0.5 --renderer $r --size 32x16 --angle 30 --elevation 20 --macro-levels 2 \
    --out "$tmp/$r.txt" >"$tmp/$r.log" 2>&1 || { echo "FAIL: steps --renderer $r"; cat "$tmp/$r.log"; fail=1; }
done
if /usr/bin/python3 - "$tmp" <<'PY'
import sys
d = sys.argv[1]
def load(r):
    lines = open(f"{d}/{r}.txt").read().splitlines()
    assert lines[0].startswith("# octbench steps: ") and f"renderer {r} L 2 size 32x16" in lines[0], lines[0]
    assert lines[1].startswith("# per pixel: x y hit steps"), lines[1]
    rows = {}
    for l in lines[2:]:
        x, y, hit, s = l.split()
        assert hit in "01" and (s == "-" or set(s) <= set("mMnEN")), l
        rows[(int(x), int(y))] = (hit, "" if s == "-" else s)
    assert sorted(rows) == [(x, y) for x in range(32) for y in range(16)] and len(lines) == 2 + 512, len(lines)
    return rows
ref = load("reference")
cells = lambda s: "".join(c for c in s if c in "EN")
assert any("N" in s for _, s in ref.values()) and any("m" in s for _, s in ref.values()), "a scene with both"
for r in ("fullstack", "parentstore", "skipstore", "stackless"):
    o = load(r)
    bad = [p for p in ref if ref[p][0] != o[p][0] or cells(ref[p][1]) != cells(o[p][1])]
    assert not bad, (r, bad[:3])
    assert any("n" in s for _, s in o.values()), r
dda = load("dda")
assert all(set(s) <= set("EN") for _, s in dda.values())
assert all(ref[p][0] == dda[p][0] and ref[p][1].count("N") == dda[p][1].count("N")
           and ref[p][1].replace("E", "").replace("m", "").replace("M", "") == dda[p][1].replace("E", "") for p in ref)
PY
then echo "ok: format, and every exact traversal walks the reference's cells"; else echo "FAIL: steps files"; fail=1; fi
if /usr/bin/python3 "$model" "$tmp/fullstack.txt" --tile 16x2 >"$tmp/model.out" 2>&1 &&
   grep -q "^nested slowest warp" "$tmp/model.out" && grep -q "^flat / nested: slowest warp" "$tmp/model.out"; then
  echo "ok: warp model reads it"
else
  echo "FAIL: warp model"; cat "$tmp/model.out"; fail=1
fi
for r in march oracle all; do
  if "$bin" steps $ml --iso 0.5 --renderer $r --size 8x8 --out "$tmp/x.txt" >"$tmp/bad.log" 2>&1; then
    echo "FAIL: --renderer $r accepted"; fail=1
  elif [ -e "$tmp/x.txt" ]; then
    echo "FAIL: --renderer $r left a file"; fail=1
  else
    echo "ok: --renderer $r refused: $(head -1 "$tmp/bad.log")"
  fi
done
# --cell-masks on (core/cell_mask.h): the same pixels, hits and non-empty cells, every E an e (a cell the
# mask steps over unread), no leaf test changed on this (NaN-free) volume; dda reads no masks.
# --beam 4 (core/beam.h): the same pixels, hits, non-empty leaf tests and cells in the same order; dda
# steps fewer empty cells (E) in all.
for r in reference fullstack dda; do
  for v in "masks --cell-masks on" "beam --beam 4"; do
    "$bin" steps $ml --iso 0.5 --renderer $r --size 32x16 --angle 30 --elevation 20 --macro-levels 2 ${v#* } \
      --out "$tmp/$r-${v%% *}.txt" >"$tmp/$r-${v%% *}.log" 2>&1 || { echo "FAIL: steps ${v#* } $r"; fail=1; }
  done
done
if /usr/bin/python3 - "$tmp" <<'PY'
import sys
d = sys.argv[1]
def rows(name):
    lines = open(f"{d}/{name}.txt").read().splitlines()
    return lines[0], {tuple(l.split()[:2]): tuple(l.split()[2:]) for l in lines[2:]}
held = lambda s: "".join(c for c in s if c not in "Emn-")  # the non-empty leaf tests (M) and cells (N)
for r in ("reference", "fullstack", "dda"):
    h, plain = rows(r)
    hm, masked = rows(r + "-masks")
    hb, beam = rows(r + "-beam")
    assert hm.endswith("cell_masks on beam 0") and h.endswith("cell_masks off beam 0") and hb.endswith("beam 4"), \
        (h, hm, hb)
    assert plain.keys() == masked.keys() == beam.keys()
    for p, (hit, s) in plain.items():
        want = s if r == "dda" else s.replace("E", "e")
        assert masked[p] == (hit, want), ("masks", r, p, s, masked[p])
        assert beam[p][0] == hit and held(beam[p][1]) == held(s), ("beam", r, p, s, beam[p])
    assert r == "dda" or any("e" in s for _, s in masked.values()), r
    assert r != "dda" or sum(s.count("E") for _, s in beam.values()) < sum(s.count("E") for _, s in plain.values())
PY
then echo "ok: --cell-masks on: the same steps, E stepped over unread as e (dda: unchanged); --beam 4: the same hits and non-empty steps, dda fewer empty ones"
else echo "FAIL: masked or beam steps"; fail=1; fi
# octbench probe (GPU only): its input refused before any GPU is looked for (CLI11's validation exit
# code), then, on a machine without one, the GPU's absence named.
probe() { "$bin" probe $ml --iso 0.5 "$@" >"$tmp/probe.log" 2>&1; }
refused() {  # refused WHAT PATTERN ARGS...: probe ARGS must fail, saying PATTERN
  local what=$1 pat=$2; shift 2
  if probe "$@"; then echo "FAIL: probe $what accepted"; fail=1
  elif grep -q -- "$pat" "$tmp/probe.log"; then echo "ok: probe $what refused: $(head -1 "$tmp/probe.log")"
  else echo "FAIL: probe $what"; cat "$tmp/probe.log"; fail=1; fi
}
refused "--pixels 1,2,3" "X,Y" --pixels 1,2,3
refused "without pixels" "one of the two"
refused "--renderer march" "not the oracle or march" --renderer march --pixels 1,1
refused "--schedule persistent" "blocks or spread" --schedule persistent --slowest 1
if probe --pixels 1,1; then echo "ok: probe ran (a GPU is here)"
elif grep -qi "gpu" "$tmp/probe.log"; then echo "ok: probe without a GPU: $(head -1 "$tmp/probe.log")"
else echo "FAIL: probe --pixels 1,1"; cat "$tmp/probe.log"; fail=1; fi
exit $fail
