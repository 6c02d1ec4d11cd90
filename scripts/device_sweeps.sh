#!/usr/bin/env bash
# The scripted GPU runs of issues 9 and 11: the thesis sweeps (table 6.1 on the
# stand-ins, 6.3/6.4 block sizes and shapes, 2D vs linear tree), resampled
# volumes and 2048^2 images, Nsight Compute summaries of every timed kernel,
# compute-sanitizer on both schedules and the stability suite on the GPU.
# Run on the GPU host from the repository root, carrying .device/ (made by
# scripts/device_prepare.sh on the CPU machine: CLI11, the parent tree and a
# copy of ../shared/data, see device_run.sh), with the stages to run:
#   SHA=<commit> bash scripts/device_sweeps.sh build test ncu t61 ...
# with the commit written out here (the host's copy has no usable .git: a
# $(git rev-parse) evaluated there recorded a stale commit once).
# Stages: build test tiles quick pair compare sched spec flat autocheck autoall ncu ncuvol t61 t62 t65 scaled s2048 sizes sanitize t63 t64 place stability error fmad coop knobs big masks masksbig wide beam beambig beamcheck esvo session probe beyond beyondbig sass.
# t62 needs a build with the caps: CAPS="0;32;40;48;64;96;128" B=/tmp/b3.
# The build lives in $B (default /tmp/b2, outside the carried tree, so a warm
# machine keeps it between calls); "build" is a no-op when it is up to date.
# Each stage tars its results to $OUT/sweeps.tar.gz (Nsight reports to
# $OUT/ncu.tar.gz), so a run cut short keeps what finished.
# With PREBUILT=.device/prebuilt-NAME.tar.xz (scripts/device_prebuild.sh, built
# on the CPU machine) "build" unpacks those binaries instead of building, into
# .device/unpacked-new under the repository (where repositoryRoot() finds
# tests/data from the binaries), or builds the carried tree there if they do
# not run; PREBUILT_BASE does the same for the parent of pair and compare
# (.device/unpacked-base).
set -uo pipefail
R=$PWD; W=${W:-/tmp/w2}; B=${B:-/tmp/b2}; mkdir -p "$W"
# The parent of pair and compare: its source tree and its build.
BASE=${BASE:-$R/.device/base}; BB=${BB:-/tmp/bbase}
[ -n "${PREBUILT:-}" ] && B=$R/.device/unpacked-new
[ -n "${PREBUILT_BASE:-}" ] && BB=$R/.device/unpacked-base
export LD_LIBRARY_PATH=$R/.device/unpacked-new/lib:$R/.device/unpacked-base/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}
# unpack TARBALL DIR: a prebuilt tree into DIR; its status is whether its octbench runs here.
unpack() { rm -rf "$2"; mkdir -p "$2" && tar -xJf "$1" -C "$2" && sed -n 1p "$2/BUILD_INFO" \
  && "$2/harness/octbench" --help > /dev/null || { echo "unpack $1: failed"; ldd "$2/harness/octbench" | grep 'not found'; return 1; }; }
# build_tree SRC DIR SHA CAPS TAG TARGETS...: configures DIR once with the device build's settings and builds
# TARGETS, logging to conf$TAG.log and build$TAG.log; its status is ninja's.
build_tree() { local src=$1 dir=$2 sha=$3 caps=$4 tag=$5 s rc; shift 5
  [ -f "$dir/build.ninja" ] || cmake -S "$src" -B "$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOCTBENCH_WITH_OIIO=OFF \
    -DCMAKE_PREFIX_PATH="$R/.device/cli11" -DOCTBENCH_GIT_SHA="$sha" -DOCTBENCH_GIT_DIRTY=0 \
    -DOCTBENCH_REGISTER_CAPS="$caps" -DOCTBENCH_CUDA_SPLIT_COMPILE=2 > "$W/conf$tag.log" 2>&1 || tail "$W/conf$tag.log"
  s=$(date +%s); ninja -C "$dir" "$@" > "$W/build$tag.log" 2>&1; rc=$?
  echo "build${tag/-/ } rc=$rc $(( $(date +%s)-s )) s"; grep -m3 -i ' error' "$W/build$tag.log"; return $rc; }
# The parent's octbench-bench in $BB: unpacked from $PREBUILT_BASE, else (or if those do not run) built from $BASE.
base_tree() { if [ -n "${PREBUILT_BASE:-}" ] && unpack "$PREBUILT_BASE" "$BB"; then :
  else [ -n "${PREBUILT_BASE:-}" ] && { echo "base: building $BASE instead"; rm -rf "$BB"; }
    build_tree "$BASE" "$BB" "${BASE_SHA:-unknown}" 0 -base octbench-bench; fi; }
export OCTBENCH_DATA=${OCTBENCH_DATA:-$R/.device/data}
D=$OCTBENCH_DATA
O=$B/harness/octbench; BENCH=$B/harness/octbench-bench
pack() { tar -czf "$OUT/sweeps.tar.gz" -C "$W" --exclude='*.ncu-rep' .; }
bench() { local tag=$1 lim=$2; shift 2; local s=$(date +%s)
  timeout "$lim" "$BENCH" "$@" --benchmark_out="$W/bench-$tag.json" --benchmark_out_format=json > "$W/bench-$tag.log" 2>&1
  echo "$tag rc=$? $(( $(date +%s)-s )) s $(grep -ci 'error' "$W/bench-$tag.log") error lines"; pack; }
# ncu_engine STAGE RENDERER...: Nsight's thread and warp instructions of each renderer's timed kernel on engine
# 512^2 (one frame, --stats beside it), its details and raw CSV (analysis/ncu_summary.py, renderer_table.py --ncu).
ncu_engine() { local stage=$1 r; shift
  for r in "$@"; do
    timeout 40 ncu --kernel-name-base demangled -k 'regex:(\(bool\)0>\(|renderKernelCapped<)' -c 1 --section LaunchStats \
      --section WarpStateStats --metrics smsp__thread_inst_executed.sum,smsp__inst_executed.sum -o "$W/ncu-$r-auto" -f \
      "$O" render "$D/engine.nrrd" --iso 80 --renderer "$r" --device gpu --size 512x512 --stats "$W/ncu-$r-auto-stats.json" \
      > "$W/ncu-$r-auto.log" 2>&1
    echo "ncu $stage-stage $r rc=$?"
    ncu -i "$W/ncu-$r-auto.ncu-rep" --csv --page details > "$W/ncu-$r-auto-details.csv" 2>/dev/null
    ncu -i "$W/ncu-$r-auto.ncu-rep" --csv --page raw > "$W/ncu-$r-auto-raw.csv" 2>/dev/null
  done; }
# The shared pairs of the GPU agreement check (scripts/device_run.sh).
SETS="bucky:128 tooth:160 engine:80 bonsai:40 aneurism:80 headsq:500 headsq:1150 cranium:226 cranium:-142 stent:300 brain1:1000"
K4=dda,reference,fullstack,stackless; K5=$K4,oracle
ALL=dda,reference,fullstack,parentstore,skipstore,stackless,stackless-thesis,wide,esvo,oracle
EXACT=dda,reference,fullstack,parentstore,skipstore,stackless,wide,esvo,oracle
# The thesis' datasets: engine as shipped and the two stand-ins (results/nvidia-h100-80gb-hbm3/README.md, table 6.1).
THESIS=engine,cranium@512x512x174,engine@1004x525x439
# octbench error's configurations (harness/commands/error.cpp), for their GPU
# times at its image size (analysis/error_plot.py matches them by label).
MARCH=$(for h in 2 1 0.5 0.25 0.125 0.0625; do for k in 0 4; do for s in 0 1; do printf '%s:%s:%s,' $h $k $s; done; done; done)
for stage in "$@"; do case $stage in
build)
  nvidia-smi --query-gpu=name,driver_version,clocks.sm,clocks.max.sm,temperature.gpu --format=csv | tee "$W/gpu.csv"
  # The stage's status (pair checks it): whether the binaries are there. Prebuilt binaries that do not run
  # here (never yet tried on a GPU host) fall back to building the carried tree in the same place, so a
  # call still measures; $SHA should then name a commit whose built sources equal the tree's.
  if [ -n "${PREBUILT:-}" ] && unpack "$PREBUILT" "$B"; then :
  else [ -n "${PREBUILT:-}" ] && { echo "build: building the carried tree instead"; rm -rf "$B"; }
    build_tree "$R" "$B" "${SHA:-unknown}" "${CAPS:-0}" "" octbench octbench-bench gpu_render_test; fi ;;
test)
  timeout 240 "$B/tests/gpu_render_test" > "$W/gpu_render_test.log" 2>&1
  echo "gpu_render_test rc=$? $(grep -E '^\[  (PASSED|FAILED)' "$W/gpu_render_test.log" | tr '\n' ' ')"; pack ;;
ncu)
  # One frame of engine (iso 80, 512^2, L3, angle 0) per renderer and kernel
  # (specialised and generic, core/spec.h): the timed kernel profiled, and
  # the same frame's per-ray counters from --stats.
  # NCU_MASKS="off on" profiles each with occupancy masks off and on (as renderers <r>-masksoff and
  # <r>-maskson for analysis/ncu_summary.py); NCU_KERNELS="auto" only the timed kernel the bench runs.
  for r in ${RENDERERS:-${ALL//,/ }}; do for kern in ${NCU_KERNELS:-auto generic}; do for mk in ${NCU_MASKS:-off}; do
    t=$r-$kern; [ -n "${NCU_MASKS:-}" ] && t=$r-masks$mk-$kern
    # The timed kernel, not the counting one launched first: ncu demangles the
    # generic kernels' Count argument as "(bool)0>(" / "(bool)1>(" (a run at
    # 4f8fb60 with the pattern ">>, 0>(" matched none of them), and the
    # specialised kernels are renderKernelCapped (128 cap).
    timeout 40 ncu --kernel-name-base demangled -k 'regex:(\(bool\)0>\(|renderKernelCapped<)' -c 1 --section SpeedOfLight --section Occupancy \
      --section LaunchStats --section WarpStateStats --section SchedulerStats --section SourceCounters \
      --metrics sm__cycles_active.avg,sm__cycles_elapsed.avg,smsp__thread_inst_executed.sum,smsp__inst_executed.sum \
      -o "$W/ncu-$t" -f "$O" render "$D/engine.nrrd" --iso 80 --renderer "$r" --device gpu --size 512x512 \
      --kernel $kern --cell-masks $mk --stats "$W/ncu-$t-stats.json" > "$W/ncu-$t.log" 2>&1
    echo "ncu $t rc=$?"
    ncu -i "$W/ncu-$t.ncu-rep" --csv --page details > "$W/ncu-$t-details.csv" 2>/dev/null
    ncu -i "$W/ncu-$t.ncu-rep" --csv --page raw > "$W/ncu-$t-raw.csv" 2>/dev/null
    # Per SASS instruction: executions and stall samples (what the instructions per step are spent on).
    ncu -i "$W/ncu-$t.ncu-rep" --csv --page source --print-source sass > "$W/ncu-$t-sass.csv" 2>"$W/ncu-$t-sass.err"
    tar -czf "$OUT/ncu.tar.gz" -C "$W" $(cd "$W" && ls ncu-*.ncu-rep); pack
  done; done; done ;;
sass)
  # Issue 31 item 3: where a step's cycles go, per instruction. Per renderer (RENDERERS, default the
  # reference, fullstack, stackless and esvo) the timed kernel of engine 512^2 (L3, angle 0) with Nsight's
  # source counters: its SASS with per-instruction executions and stall samples (the source page), and
  # the same kernel's SASS from the binary (cuobjdump; its name from the timed spec, KernelSpec<1,1,7,0,0,1>).
  for r in ${RENDERERS:-reference fullstack stackless esvo}; do
    timeout 60 ncu --kernel-name-base demangled -k 'regex:renderKernelCapped<' -c 1 --section SourceCounters \
      --section WarpStateStats --import-source no -o "$W/sass-$r" -f "$O" render "$D/engine.nrrd" --iso 80 \
      --renderer "$r" --device gpu --size 512x512 > "$W/sass-$r.log" 2>&1
    echo "sass $r rc=$?"
    ncu -i "$W/sass-$r.ncu-rep" --csv --page source --print-source sass > "$W/sass-$r.csv" 2> "$W/sass-$r.err" \
      || ncu -i "$W/sass-$r.ncu-rep" --csv --page source > "$W/sass-$r.csv" 2>> "$W/sass-$r.err"
    c=$(echo "$r" | sed -e 's/^./\U&/' -e 's/store$/Store/' -e 's/^Fullstack/FullStack/')Traversal
    k="_ZN3oct3gpu18renderKernelCappedINS_${#c}${c}ENS_5SceneINS_13TexVolumeViewIhEENS_13TexOctreeViewIhEENS_10KernelSpecILNS_11CompositingE1ELNS_9IsoChoiceE1ELi7ELb0ELb0ELNS_11ShadeChoiceE1EEEEELi128EEEvT0_P6float4PyNS0_12WarpTimelineEj"
    cuobjdump -sass -fun "$k" "$O" > "$W/sass-$r.sass" 2>&1; echo "cuobjdump $r rc=$? $(grep -c '/\*[0-9a-f]*\*/' "$W/sass-$r.sass") lines"
    pack
  done ;;
probe)
  # Issue 31 item 1: every pixel of the 4 slowest warps of one timed launch traced alone with clock64 at
  # every event (octbench probe), then each of those warps traced again as one warp alone (its 32 rays side by
  # side: the frame's warp against the warp alone against its slowest ray alone), every renderer that walks
  # cells, masks off and on, blocks and spread, on the warp model's three volumes (PROBE_SETS, PROBE_MASKS narrow it).
  for v in ${PROBE_SETS:-engine:80 aneurism:80 bonsai:40}; do for mk in ${PROBE_MASKS:-off on}; do for sc in blocks spread; do
    t=${v%%:*}-$sc-$mk
    timeout 60 "$O" probe "$D/${v%%:*}.nrrd" --iso ${v##*:} --renderer all --slowest 4 --schedule $sc --cell-masks $mk \
      --json "$W/probe-$t.json" > "$W/probe-$t.log" 2>&1
    echo "probe $t rc=$?"
  done; done; done; pack ;;
ncuvol)
  # Issue 10: instructions per step on every shared volume (512^2, L3, angle 0), every renderer, both kernel
  # requests: one ncu process per volume and request profiles every timed kernel of `--renderer all` with the
  # few metrics analysis/ncu_volumes.py needs; the same frames' per-ray counters from --stats.
  for p in $SETS; do n=${p%%:*} i=${p##*:}; for kern in auto generic; do
    t=$n-$i-$kern
    timeout 120 ncu --kernel-name-base demangled -k 'regex:(\(bool\)0>\(|renderKernelCapped<)' \
      --metrics gpu__time_duration.sum,smsp__thread_inst_executed.sum,smsp__inst_executed.sum,sm__cycles_active.avg,sm__cycles_elapsed.avg,launch__registers_per_thread \
      -o "$W/ncuvol-$t" -f "$O" render "$D/$n.nrrd" --iso "$i" --renderer all --device gpu --size 512x512 \
      --kernel $kern --stats "$W/ncuvol-$t-stats.json" > "$W/ncuvol-$t.log" 2>&1
    echo "ncuvol $t rc=$?"
    ncu -i "$W/ncuvol-$t.ncu-rep" --csv --page raw > "$W/ncuvol-$t-raw.csv" 2>/dev/null
  done; pack; done ;;
pair)
  # A change and its parent from one call's start, for a short device budget: both trees built at once (the
  # change in $B, the parent $BASE in $BB as in compare); gpu_render_test and compute-sanitizer on the change
  # as soon as it is there, while the GPU would idle for the parent's build (a prebuilt change is there in
  # seconds); then the change's bench and the parent's, each packed as it ends (flags: $CMP; default every
  # exact renderer on every shared volume, L3, blocks and spread schedules, no counting orbit). Nothing timed
  # runs beside a build.
  CMP=${CMP:---levels 3 --renderers $EXACT --no-counters --schedules blocks,spread}
  bash "$0" build & pn=$!
  base_tree & pb=$!
  wait $pn; rn=$?
  [ $rn = 0 ] && bash "$0" test sanitize
  wait $pb; rb=$?; pack
  # A failed build leaves an old binary on a warm machine: bench nothing then.
  [ $rn = 0 ] && [ $rb = 0 ] || { echo "pair: build failed (new rc=$rn, base rc=$rb)"; continue; }
  bench cmp-new 200 $CMP
  BENCH=$BB/harness/octbench-bench bench cmp-base 200 $CMP ;;
compare)
  # A change against its parent in one call: the source tree at $BASE (default .device/base, e.g.
  # `git archive <parent> | tar -x -C .device/base`) built in $BB, then the same bench with both builds,
  # base first: every exact renderer on every shared volume, L3, no counting orbit (flags: $CMP).
  CMP=${CMP:---levels 3 --renderers $EXACT --no-counters}
  base_tree
  BENCH=$BB/harness/octbench-bench bench cmp-base 200 $CMP
  bench cmp-new 200 $CMP ;;
tiles)
  # Issue 9: every renderer's launch timeline (harness/record/tile_times.h) on engine at 512^2 and 2048^2, every
  # schedule (TILE_SCHEDULES): the summaries in the stats, and at 512^2 each warp's (tile's) SM, start and end as CSV.
  for sz in ${TILE_SIZES:-512 2048}; do for sc in ${TILE_SCHEDULES:-blocks persistent spread}; do
    t=engine-$sz-$sc; csv=(); [ $sz = 512 ] && csv=(--tile-times "$W/tiles-$t.csv")
    timeout 60 "$O" render "$D/engine.nrrd" --iso 80 --renderer all --device gpu --size ${sz}x$sz --schedule $sc \
      "${csv[@]}" --stats "$W/tiles-$t.json" > "$W/tiles-$t.log" 2>&1
    echo "tiles $t rc=$?"; sed -n '/one more timed/,$p' "$W/tiles-$t.log"
  done; done; pack ;;
# The new build alone, when a call has no room for the parent's build (compare): the exact renderers
# that bound the study on four volumes, both schedules, no counting orbit.
quick) bench quick 120 --levels 3 --renderers $K5 --datasets engine,aneurism,bonsai,headsq --no-counters --schedules blocks,persistent ;;
# Issue 9: the three schedules (blocks, persistent, spread lanes) on every shared pair at 512^2, and on
# engine and aneurism at 2048^2 (many waves: the throughput regime; SCHED_2048=0 leaves it out).
sched)
  bench sched 200 --levels 3 --renderers $EXACT --no-counters --schedules ${SCHEDULES:-blocks,persistent,spread}
  [ "${SCHED_2048:-1}" = 0 ] || bench sched2048 150 --datasets engine,aneurism --levels 3 --renderers $EXACT --no-counters \
    --schedules ${SCHEDULES:-blocks,persistent,spread} --size 2048x2048 --frames 90 ;;
# Issue 10: auto over L 2..5 against every fixed renderer and L on every shared pair.
autoall) bench autoall 420 --renderers ${EXACT%,oracle},auto --levels all ;;
autocheck) bench autocheck 150 --datasets stent,tooth,engine,headsq,aneurism,bonsai --renderers ${EXACT%,oracle},auto --levels 3 ;;
spec) bench spec 330 --levels 3 --renderers $ALL,march,auto --kernels auto,generic ;;
# Issue 10: the flat (unlit) kernels beside the lit ones, specialised and generic, in one run.
flat) bench flat 200 --datasets ${FLAT_SETS:-engine,bonsai,headsq,aneurism} --levels 3 --renderers ${EXACT%,oracle} --shadings lit,flat --kernels auto,generic ;;
t61) bench t61 150 --datasets engine,cranium@512x512x174,engine@1004x525x439 --levels 2,3,4,5 --kernels generic ;;
# Issue 9's growth target (256 -> 1024 on the longest side): the shipped volume beside its resamplings, one run.
scaled) bench scaled 150 --datasets engine,engine@512,engine@1024,aneurism,aneurism@512,aneurism@1024 --renderers $K5 --levels 3 --schedules blocks,persistent,spread ;;
s2048) bench s2048 90 --datasets engine,aneurism --renderers $K5 --levels 3 --schedules blocks,persistent --size 2048x2048 --frames 90 ;;
sanitize)
  for tool in memcheck racecheck; do for sc in blocks persistent spread; do
    [ $tool = racecheck ] && [ $sc != blocks ] && continue
    timeout 40 compute-sanitizer --tool $tool --error-exitcode 9 "$O" render "$D/bucky.nrrd" --iso 128 \
      --renderer all --device gpu --size 64x64 --schedule $sc > "$W/sanitize-$tool-$sc.log" 2>&1
    echo "$tool $sc rc=$? $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$W/sanitize-$tool-$sc.log" | tail -1)"; done; done; pack ;;
t65) bench t65 120 --datasets engine,cranium@512x512x174,engine@1004x525x439 --renderers $K4 --levels 3 --tree-caches none,shared ;;
t62) bench t62 200 --datasets $THESIS --renderers $ALL --levels 3 --regs 0,32,40,48,64,96,128 --kernels generic ;;
t63) bench t63 150 --datasets $THESIS --renderers $ALL --levels 3 --blocks 32x1,8x4,8x8,16x8,16x16,32x16,32x32 --kernels generic ;;
t64) bench t64 150 --datasets $THESIS --renderers $ALL --levels 3 --blocks 32x2,16x4,8x8,4x16,2x32,64x4,32x8,16x16,8x32 --kernels generic ;;
place) bench place 120 --datasets $THESIS --renderers $ALL --levels 3 --placements tex3d-tex2d,tex3d-linear --kernels generic ;;
sizes)
  bench size1024 150 --datasets $THESIS --renderers $ALL --levels 3 --size 1024x1024 --kernels generic
  bench size2048 200 --datasets $THESIS --renderers $ALL --levels 3 --size 2048x2048 --kernels generic --frames 90 ;;
error)
  # 256x256 (octbench error's size), 360 x 1 deg, L3, the specialised kernels where the curated set has one.
  E="--levels 3 --size 256x256 --no-counters"
  bench err-exact 120 $E --renderers $EXACT
  bench err-linear 60 $E --renderers reference --iso-tests linear
  bench err-thesis 60 $E --renderers stackless-thesis --stackless-thresholds 0.0001,0.001,0.01,0.1
  bench err-ert 60 $E --renderers reference --compositing 0.3:0.9,0.3:0.95,0.3:0.99,0.3:1
  bench err-march 300 $E --renderers march --march "${MARCH%,}" ;;
stability)
  timeout 90 "$O" stability --device gpu --json "$W/stability-gpu.json" > "$W/stability-gpu.log" 2>&1
  echo "stability gpu rc=$?"; tail -3 "$W/stability-gpu.log"; pack ;;
fmad)
  # Issue 12: the kernels without FMA contraction (-DOCTBENCH_CUDA_FMAD=OFF, its own build in $B4) against the
  # default build: GPU/CPU agreement on the 11 shared pairs (512^2, angle 0), the stability suite through the
  # GPU kernels, and the speed of both builds in one call.
  B4=${B4:-/tmp/b4}
  [ -f "$B4/build.ninja" ] || cmake -S "$R" -B "$B4" -G Ninja -DCMAKE_BUILD_TYPE=Release -DOCTBENCH_WITH_OIIO=OFF \
    -DCMAKE_PREFIX_PATH="$R/.device/cli11" -DOCTBENCH_GIT_SHA="${SHA:-unknown}" -DOCTBENCH_GIT_DIRTY=0 \
    -DOCTBENCH_CUDA_FMAD=OFF -DOCTBENCH_CUDA_SPLIT_COMPILE=2 > "$W/conf-fmad.log" 2>&1 || tail "$W/conf-fmad.log"
  s=$(date +%s); ninja -C "$B4" octbench octbench-bench > "$W/build-fmad.log" 2>&1
  echo "build fmad=off rc=$? $(( $(date +%s)-s )) s"
  for fm in on off; do
    bin=$B; [ $fm = off ] && bin=$B4; mkdir -p "$W/agree-fmad-$fm"
    for p in bucky:128 tooth:160 engine:80 bonsai:40 aneurism:80 headsq:500 headsq:1150 cranium:226 cranium:-142 \
             stent:300 brain1:1000; do
      n=${p%%:*} i=${p##*:}
      timeout 60 "$bin/harness/octbench" render "$D/$n.nrrd" --iso "$i" --renderer all --device gpu \
        --stats "$W/agree-fmad-$fm/agree-$n-$i.json" > "$W/agree-fmad-$fm/agree-$n-$i.log" 2>&1 || echo "agree $fm $n $i rc=$?"
    done
    timeout 90 "$bin/harness/octbench" stability --device gpu --json "$W/stability-gpu-fmad-$fm.json" \
      > "$W/stability-gpu-fmad-$fm.log" 2>&1
    echo "stability gpu fmad=$fm rc=$? $(tail -1 "$W/stability-gpu-fmad-$fm.log")"
    BENCH=$bin/harness/octbench-bench bench fmad-$fm 120 --datasets engine,bonsai,headsq,aneurism --renderers $EXACT \
      --levels 3 --no-counters
  done ;;
coop)
  # Issue 26: cooperative slow rays (core/coop.h) against the plain generic kernel in one run (--coops -1 is
  # the plain one; cooperative kernels are generic): compute-sanitizer on the cooperative kernels; every shared
  # pair at 512^2, L3, blocks and spread; engine and aneurism at 2048^2 (90 frames); the 1024 resamplings.
  # Each benchmark also records its launch timeline (longest_share, tile_max_us, sm_busy).
  CR=${COOP_RENDERERS:-reference,fullstack,stackless}; CB=${COOPS:--1,0,2,8}
  for tool in memcheck racecheck; do
    timeout 40 compute-sanitizer --tool $tool --error-exitcode 9 "$O" render "$D/bucky.nrrd" --iso 128 \
      --renderer all --device gpu --size 64x64 --coop 0 --kernel generic > "$W/sanitize-$tool-coop.log" 2>&1
    echo "$tool coop rc=$? $(grep -E 'ERROR SUMMARY|RACECHECK SUMMARY' "$W/sanitize-$tool-coop.log" | tail -1)"; done
  bench coop 200 --levels 3 --renderers $CR --kernels generic --no-counters --schedules blocks,spread --coops $CB
  bench coop2048 90 --datasets engine,aneurism --levels 3 --renderers $CR --kernels generic --no-counters \
    --schedules blocks --coops $CB --size 2048x2048 --frames 90
  bench coopscaled 120 --datasets engine@1024,aneurism@1024 --levels 3 --renderers $CR --kernels generic \
    --no-counters --schedules blocks,spread --coops $CB ;;
knobs)
  # Issue 27: octbench-bench's knob axes built from the renderers' declared knobs (variants/params.h): march
  # settings through --settings, a stackless-thesis threshold, both iso tests; then the plain generic kernels of
  # the coop stage's baseline (engine, aneurism; reference, fullstack, stackless; blocks) through the GpuSession
  # seam the bench now shares with every command.
  bench knobs 90 --datasets engine --levels 3 --renderers march,stackless-thesis --frames 30 --iso-tests exact,linear \
    --settings march:march_step=0.25:march_refine=2,march:march_step=1:march_skip_empty=1 --stackless-thresholds 0.01
  bench seam 120 --datasets engine,aneurism --levels 3 --renderers reference,fullstack,stackless --kernels generic \
    --no-counters ;;
big)
  # Issue 26 item 4: the 2048^3-class volumes (engine resampled to 2048x2048x1024, 4 GB uint8; aneurism to
  # 2048^3, 8 GB) through every renderer at 512^2 (360 frames) and 2048^2 (90), L3, blocks; every benchmark
  # reports the scene's load, resample, octree-build and upload times (load_ms, resample_ms, tree_build_ms,
  # upload_ms) apart from its frame times.
  bench big512 240 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers all --no-counters
  bench big2048 240 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers all --no-counters \
    --size 2048x2048 --frames 90 ;;
masks)
  # Issue 31 item 2: occupancy masks off against on (core/cell_mask.h), one binary, one call: off is each
  # renderer's baseline, dda (which never reads them) the plain one. Every shared volume at 512^2, L3, blocks,
  # with counters and the launch timeline (tile_max_us: the longest warp); spread on the three volumes of the
  # warp model's cells; engine and aneurism at 2048^2.
  bench masks512 200 --levels 3 --renderers $EXACT --cell-masks off,on
  bench masksspread 120 --datasets engine,aneurism,bonsai --levels 3 --renderers $EXACT --cell-masks off,on \
    --schedules spread --no-counters
  bench masks2048 150 --datasets engine,aneurism --levels 3 --renderers $EXACT --cell-masks off,on --size 2048x2048 \
    --frames 90 --no-counters
  # The masks' timeline on engine at 512^2 (render's summary line per renderer).
  for m in off on; do
    timeout 60 "$O" render "$D/engine.nrrd" --iso 80 --renderer all --device gpu --cell-masks $m \
      --stats "$W/masks-engine-$m.json" > "$W/masks-engine-$m.log" 2>&1
    echo "render engine masks $m rc=$?"; grep -E 'cell masks|identical|agree|DIFFER' "$W/masks-engine-$m.log"
  done; pack ;;
masksbig)
  # The 2048^3-class volumes (engine 2048x2048x1024, aneurism 2048^3, resampled here) with masks off and on at
  # 512^2 and 2048^2: mask_bytes and mask_build_ms beside the frame times.
  bench masksbig512 200 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers dda,reference,fullstack,stackless \
    --cell-masks off,on --no-counters
  bench masksbig2048 200 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers reference,fullstack,stackless \
    --cell-masks off,on --no-counters --size 2048x2048 --frames 90 ;;
wide)
  # Issue 32 item 1: wide (the masks' 64-ary occupancy tree, always with its masks) beside dda, reference and
  # the stack variants with masks off and on, one binary, one call: every shared pair at 512^2 (L3, blocks, the
  # launch timeline's longest warp in each case), spread on the warp model's three volumes, engine and aneurism
  # at 2048^2, and the 2048^3-class volumes (resampled here) at 512^2 and 2048^2 with the masks' build times.
  bench wide512 150 --levels 3 --renderers dda,reference,fullstack,stackless,wide --cell-masks off,on --no-counters
  bench widespread 90 --datasets engine,aneurism,bonsai --levels 3 --renderers dda,reference,fullstack,stackless,wide \
    --cell-masks off,on --schedules spread --no-counters
  bench wide2048 120 --datasets engine,aneurism --levels 3 --renderers dda,reference,fullstack,stackless,wide \
    --cell-masks off,on --size 2048x2048 --frames 90 --no-counters
  bench widebig512 200 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers reference,fullstack,wide \
    --cell-masks off,on --no-counters
  bench widebig2048 200 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers reference,fullstack,wide \
    --cell-masks off,on --no-counters --size 2048x2048 --frames 90 ;;
beam)
  # Issue 32 item 3: the beam (core/beam.h) off and over 8x8 and 16x16 tiles, one binary, one call: every shared
  # pair at 512^2 (L3, blocks; the launch timeline's longest warp in each case), spread on the warp model's three
  # volumes, engine and aneurism at 2048^2. Masks off (wide always has its own).
  bench beam512 150 --levels 3 --renderers dda,reference,fullstack,stackless,wide --beams 0,8,16 --no-counters
  bench beamspread 90 --datasets engine,aneurism,bonsai --levels 3 --renderers dda,reference,fullstack,stackless,wide \
    --beams 0,8,16 --schedules spread --no-counters
  bench beam2048 120 --datasets engine,aneurism --levels 3 --renderers dda,reference,fullstack,stackless,wide \
    --beams 0,8,16 --size 2048x2048 --frames 90 --no-counters
  # The pre-pass alone (gpu/beam.cu): its kernel's duration under Nsight Compute, one frame each.
  for sz in 512x512 2048x2048; do for bm in 8 16; do
    timeout 60 ncu --kernel-name-base demangled -k regex:beamKernel -c 1 --metrics gpu__time_duration.sum \
      "$O" render "$D/engine.nrrd" --iso 80 --renderer reference --device gpu --size $sz --beam $bm \
      > "$W/ncu-beam-engine-$sz-$bm.log" 2>&1
    echo "ncu beam $sz $bm rc=$? $(grep -m1 gpu__time_duration "$W/ncu-beam-engine-$sz-$bm.log")"
  done; done; pack ;;
esvo)
  # Issue 32 item 2: esvo (Laine and Karras' traversal) beside dda, the reference, fullstack, stackless and wide, one
  # binary, one call: every shared pair at 512^2 (L3, blocks, the launch timeline's longest warp in each case),
  # spread on the warp model's three volumes, engine and aneurism at 2048^2, the 2048^3-class volumes (resampled
  # here) at 512^2 and 2048^2; then Nsight's thread instructions of the timed kernel on engine (ESVO_NCU=0: none)
  # and the event probe of every renderer on engine.
  bench esvo512 150 --levels 3 --renderers dda,reference,fullstack,stackless,wide,esvo --no-counters
  bench esvospread 90 --datasets engine,aneurism,bonsai --levels 3 --renderers dda,reference,fullstack,stackless,wide,esvo \
    --schedules spread --no-counters
  bench esvo2048 120 --datasets engine,aneurism --levels 3 --renderers dda,reference,fullstack,stackless,wide,esvo \
    --size 2048x2048 --frames 90 --no-counters
  bench esvobig512 150 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers reference,fullstack,stackless,wide,esvo \
    --no-counters
  bench esvobig2048 200 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 \
    --renderers reference,fullstack,stackless,wide,esvo --no-counters --size 2048x2048 --frames 90
  [ "${ESVO_NCU:-1}" = 0 ] || ncu_engine esvo reference fullstack stackless esvo
  # What an event costs each of them (the probe stage's engine, blocks, masks off; the warp model's input).
  timeout 60 "$O" probe "$D/engine.nrrd" --iso 80 --renderer all --slowest 4 --schedule blocks \
    --json "$W/probe-engine-blocks-off.json" > "$W/probe-engine-blocks-off.log" 2>&1
  echo "probe engine rc=$?"; pack ;;
session)
  # Issue 33: the commands through Session on the GPU (the kernel chosen once in prepare, the launch in
  # FrameSettings): render of every renderer with --stats and --tile-times, auto, the probe's --slowest,
  # error's CPU sessions, and a launch the device refuses (exit 1 with the reason).
  timeout 60 "$O" render "$D/engine.nrrd" --iso 80 --renderer all --device gpu --stats "$W/session-render.json" \
    --tile-times "$W/session-tiles.csv" > "$W/session-render.log" 2>&1; echo "session render all rc=$?"
  timeout 60 "$O" render "$D/engine.nrrd" --iso 80 --renderer all --device gpu --schedule spread --beam 8 \
    --cell-masks on > "$W/session-render-spread.log" 2>&1; echo "session render spread beam masks rc=$?"
  timeout 90 "$O" render "$D/engine.nrrd" --iso 80 --renderer auto --device gpu > "$W/session-auto.log" 2>&1
  echo "session auto rc=$? $(grep -m1 'chosen' "$W/session-auto.log")"
  # auto with the beam offered (each candidate without and with it) where the beam pays: 2048^2.
  timeout 120 "$O" render "$D/engine.nrrd" --iso 80 --renderer auto --device gpu --beam 8 --size 2048x2048 \
    > "$W/session-auto-beam.log" 2>&1; echo "session auto beam rc=$? $(grep -m1 'auto: chose' "$W/session-auto-beam.log")"
  timeout 60 "$O" probe "$D/engine.nrrd" --iso 80 --renderer reference --slowest 1 > "$W/session-probe.log" 2>&1
  echo "session probe rc=$?"
  timeout 60 "$O" render "$D/engine.nrrd" --iso 80 --renderer reference --device gpu --block 32x32 \
    > "$W/session-refused.log" 2>&1; echo "session refused rc=$? (1 expected): $(tail -1 "$W/session-refused.log")"
  tail -4 "$W/session-render.log"; pack ;;
beamcheck)
  # compute-sanitizer over the beam's pre-pass (8 lanes a tile, shuffles) and the kernels that start there.
  for tool in memcheck synccheck; do for r in reference wide; do
    timeout 120 compute-sanitizer --tool $tool --error-exitcode 9 "$O" render "$D/engine.nrrd" --iso 80 --renderer $r \
      --device gpu --size 256x256 --beam 8 > "$W/sanitize-beam-$tool-$r.log" 2>&1
    echo "sanitize beam $tool $r rc=$? $(grep -m1 'ERROR SUMMARY' "$W/sanitize-beam-$tool-$r.log")"
  done; done; pack ;;
beambig)
  # The beam on the 2048^3-class volumes (resampled here) at 512^2 and 2048^2 (the issue's 1.3x target).
  bench beambig512 200 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers reference,fullstack,stackless,wide \
    --beams 0,8,16 --no-counters
  bench beambig2048 240 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 --renderers reference,fullstack,stackless,wide \
    --beams 0,8,16 --no-counters --size 2048x2048 --frames 90 ;;
beyond)
  # Issue 32 item 4: the thesis' variants and the traversals beyond the thesis in one table, one binary, one
  # call: every shared pair at 512^2 and engine and aneurism at 2048^2, without and with the beam (--beam 8),
  # blocks; then Nsight's thread instructions of the timed kernel on engine for the renderers the esvo stage
  # did not profile (BEYOND_NCU=0: none).
  bench beyond512 240 --levels 3 --renderers dda,reference,fullstack,parentstore,skipstore,stackless,wide,esvo \
    --beams 0,8 --no-counters
  bench beyond2048 150 --datasets engine,aneurism --levels 3 \
    --renderers dda,reference,fullstack,parentstore,skipstore,stackless,wide,esvo --beams 0,8 --no-counters \
    --size 2048x2048 --frames 90
  [ "${BEYOND_NCU:-1}" = 0 ] || ncu_engine beyond dda parentstore skipstore wide
  pack ;;
beyondbig)
  # The same on the 2048^3-class volumes (resampled here) at 512^2 and 2048^2 (wide's 1.5x and the beam's 1.3x
  # targets of issue 32).
  bench beyondbig512 200 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 \
    --renderers reference,fullstack,parentstore,skipstore,stackless,wide,esvo --beams 0,8 --no-counters
  bench beyondbig2048 240 --datasets engine@2048x2048x1024,aneurism@2048 --levels 3 \
    --renderers reference,fullstack,parentstore,skipstore,stackless,wide,esvo --beams 0,8 --no-counters \
    --size 2048x2048 --frames 90 ;;
*) echo "unknown stage $stage"; exit 2 ;;
esac; done
