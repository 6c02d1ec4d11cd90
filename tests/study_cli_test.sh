#!/usr/bin/env bash
# scripts/study.sh without a GPU: --help, a bad option, --dry-run, and a quick study through a fake
# octbench-bench (OCTBENCH_BENCH) that answers each shard with its share of a stored H200 run; one shard
# fails the first time: the study says so, and the same command again redoes only that shard, merges
# the shards, regenerates the tables and writes cards.md (the fake card beside the committed ones).
set -euo pipefail
R=$(cd "$(dirname "$0")/.." && pwd)
T=$(mktemp -d); trap 'rm -rf "$T"' EXIT
fail() { echo "study_cli_test: $*" >&2; exit 1; }

bash "$R/scripts/study.sh" --help | grep -q "^usage: scripts/study.sh" || fail "--help"
rc=0; bash "$R/scripts/study.sh" --bogus 2> "$T/err" || rc=$?
[ $rc = 2 ] && grep -q "unknown option '--bogus'" "$T/err" || fail "bad option: rc=$rc"
bash "$R/scripts/study.sh" --dry-run --quick --out "$T/dry" > "$T/dry.log"
grep -q "^\[fps 1/2\] about" "$T/dry.log" && grep -q "dry run: nothing measured" "$T/dry.log" || fail "--dry-run"
[ -z "$(ls "$T/dry/shards")" ] || fail "--dry-run wrote shards"
# The progress lines give measured durations, and the shards' add up to the total the first line states.
for q in --quick ""; do
  bash "$R/scripts/study.sh" --dry-run $q --out "$T/dry" > "$T/dry2.log"
  total=$(sed -n 's/^study: .* (\([0-9]*\) s in all measured on .*)$/\1/p' "$T/dry2.log")
  sum=$(sed -n 's/^\[[a-z0-9]* [0-9]*\/[0-9]*\] about \([0-9]*\) s (measured on an H[0-9]* at [0-9a-f]*): .*/\1/p' "$T/dry2.log" |
        awk '{ s += $1 } END { print s }')
  n=$(grep -c '^\[' "$T/dry2.log")
  [ -n "$total" ] && [ "$n" -gt 0 ] && [ "$(grep -c '(measured on an H' "$T/dry2.log")" = "$n" ] && [ "$sum" = "$total" ] ||
    { cat "$T/dry2.log"; fail "progress lines ($q): $n lines, their seconds $sum, the stated total '$total'"; }
done

cat > "$T/fake-bench" <<'PY'
#!/usr/bin/python3
import json, os, sys
args = sys.argv[1:]
if "--octbench-help" in args:
    sys.exit(0)
shard = next(a for i, a in enumerate(args) if i and args[i - 1] == "--shard")
out = next(a.split("=", 1)[1] for a in args if a.startswith("--benchmark_out="))
i, n = (int(x) for x in shard.split("/"))
stage = os.path.basename(out).split("-")[0]
with open(os.environ["FAKE_CALLS"], "a") as f:
    f.write("%s %s\n" % (stage, shard))
FAKE_GPU = "Fake Card 9000"  # cards.md must show this card beside the committed ones
flag = os.environ["FAKE_DIR"] + "/failed-once"
if stage == "fps" and i == 1 and not os.path.exists(flag):
    open(flag, "w").close()
    sys.exit(3)
with open(os.environ["FAKE_TEMPLATE"]) as f:
    j = json.load(f)
runs = [b for b in j["benchmarks"] if b.get("run_type", "iteration") == "iteration"]
j["benchmarks"] = [b for k, b in enumerate(runs) if k % n == i]
j["context"]["gpu"] = FAKE_GPU
with open(out, "w") as f:
    json.dump(j, f)
PY
chmod +x "$T/fake-bench"
export OCTBENCH_BENCH=$T/fake-bench FAKE_CALLS=$T/calls FAKE_DIR=$T FAKE_TEMPLATE=$R/results/nvidia-h200/run-040bfbe/bench-sched2048.json
rc=0; bash "$R/scripts/study.sh" --quick --out "$T/study" > "$T/run1.log" 2>&1 || rc=$?
[ $rc = 1 ] || { cat "$T/run1.log"; fail "first run: rc=$rc, expected 1 (a shard failed)"; }
grep -q "\[fps 2/2\] failed" "$T/run1.log" || fail "the failed shard is not reported"
[ -f "$T/study/shards/fps-0-of-2.json.done" ] && [ ! -f "$T/study/shards/fps-1-of-2.json.done" ] || fail "markers"
first=$(wc -l < "$T/calls")
# The stored run has neither cooperative nor resampled rows: coop.md and scaling.md fail (exit 4).
rc=0; bash "$R/scripts/study.sh" --quick --out "$T/study" > "$T/run2.log" 2>&1 || rc=$?
[ $rc = 4 ] || { cat "$T/run2.log"; fail "second run: rc=$rc, expected 4"; }
[ "$(grep -c '\[analysis\] failed' "$T/run2.log")" = 2 ] || { cat "$T/run2.log"; fail "analysis failures"; }
[ "$(sed -n "$((first + 1)),\$p" "$T/calls")" = "fps 1/2" ] || fail "the second run redid finished shards: $(cat "$T/calls")"
grep -q "\[fps 1/2\] done already" "$T/run2.log" || fail "no 'done already' line"
for f in bench-fps.json bench-sched.json bench-scaled.json tables.md STUDY.md cards.md; do
  [ -s "$T/study/$f" ] || { cat "$T/run2.log" "$T/study/analysis.log"; fail "no $f"; }
done
# STUDY.md names the commit the binary's results give (the template's context), not the source tree's.
sha=$(python3 -c 'import json, sys; print(json.load(open(sys.argv[1]))["context"]["octbench_git_sha"])' "$FAKE_TEMPLATE")
grep -q "commit $sha (the binary's)" "$T/study/STUDY.md" || { cat "$T/study/STUDY.md"; fail "STUDY.md's commit is not $sha"; }
python3 - "$T/study/bench-fps.json" "$FAKE_TEMPLATE" <<'PY' || fail "the merged fps file lost rows"
import json, sys
merged, template = (json.load(open(p)) for p in sys.argv[1:])
n = sum(1 for b in template["benchmarks"] if b.get("run_type", "iteration") == "iteration")
sys.exit(0 if len(merged["benchmarks"]) == n else 1)
PY
# cards.md: the fake card's column beside the committed cards', and its engine/dda row holds the template's
# 2048x2048 G rays/s (blocks schedule, median of the repetitions), computed here from the JSON itself.
want=$(python3 - "$FAKE_TEMPLATE" <<'PY'
import json, statistics, sys
j = json.load(open(sys.argv[1]))
want = ("renderer=dda", "dataset=engine", "iso=80", "schedule=blocks", "size=2048x2048")
v = [b["mrays_per_s"] / 1e3 for b in j["benchmarks"]
     if b.get("run_type", "iteration") == "iteration" and all(t in b["label"].split() for t in want)]
print("%.2f" % statistics.median(v))
PY
)
cardsfail() { cat "$T/study/cards.md"; fail "cards.md lacks the fake card (want $want)"; }
python3 - "$T/study/cards.md" "$want" <<'PY' || cardsfail
import sys
lines = open(sys.argv[1]).read().splitlines()
head = next(l for l in lines if l.startswith("| volume | renderer |"))
cols = [c.strip() for c in head.strip("|").split("|")]
fake = [k for k, c in enumerate(cols) if c.startswith("this run: Fake Card 9000") and c.endswith("2048² G rays/s")]
assert len(fake) == 1, cols
for committed in ("NVIDIA H100 80GB HBM3 ", "NVIDIA H200 "):  # the committed cards beside it
    assert any(c.startswith(committed) for c in cols), cols
row = next(l for l in lines if l.startswith("| engine 80 | dda |"))
cells = [c.strip() for c in row.strip("|").split("|")]
assert cells[fake[0]] == sys.argv[2], (cells, sys.argv[2])
assert any(l.startswith("- **Fake Card 9000** (this run, ") for l in lines)
PY
echo "study_cli_test: ok"
