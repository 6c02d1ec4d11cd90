#!/usr/bin/env bash
# CLI checks on bad input: writes a malformed corpus (NRRD and raw+JSON) into
# a temp dir and runs `octbench info F` and `octbench render F --iso 1 --size
# 8x8` on each file. Each must exit 1 (no signal), print nothing on stdout and
# exactly one stderr line "octbench: error: ..." naming the file, under a
# 1 GiB address-space limit (ASan builds: a 1 GiB cap per allocation, over
# which ASan aborts), and must not even try a large allocation. Also checks
# that valid input, --help and unknown options behave.
# Usage: bash tests/cli_test.sh PATH/TO/octbench
set -uo pipefail
bin=$(realpath "${1:?usage: cli_test.sh PATH/TO/octbench}")
repo=$(cd "$(dirname "$0")/.." && pwd)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
pass=0 fail=0

if grep -qa __asan_init "$bin"; then  # ASan reserves terabytes of address space; it aborts instead
  export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}max_allocation_size_mb=1024"
  limit=unlimited
else
  limit=1048576
fi

# run ARGS...: runs octbench ARGS under the memory limit; sets rc, out, err.
run() {
  (ulimit -v $limit; exec "$bin" "$@") >"$tmp/out" 2>"$tmp/err"
  rc=$?; out=$(cat "$tmp/out"); err=$(cat "$tmp/err")
}
ok() { pass=$((pass + 1)); }
bad() { fail=$((fail + 1)); echo "FAIL: $1"; [ -n "${2:-}" ] && printf '  %s\n' "$2" | head -8; }

python3 - "$tmp" <<'PY'
import gzip, json, os, struct, sys
d = sys.argv[1]
def w(name, data):
    with open(os.path.join(d, name), "wb") as f:
        f.write(data.encode() if isinstance(data, str) else data)
def nrrd(name, fields, payload=b"", attached=True):
    hdr = {"type": "uchar", "dimension": "3", "sizes": "4 4 4", "endian": "little", "encoding": "raw"}
    hdr.update(fields)
    text = "NRRD0004\n" + "".join(f"{k}: {v}\n" for k, v in hdr.items() if v is not None)
    w(name, text.encode() + (b"\n" + payload if attached else b""))
vol = bytes(range(64))
nrrd("truncated.nrrd", {}, vol[:10])
nrrd("too_long.nrrd", {}, vol + b"xyz")
nrrd("zero_dim.nrrd", {"sizes": "4 0 4"}, vol)
nrrd("negative_dim.nrrd", {"sizes": "4 -4 4"}, vol)
nrrd("huge_dims.nrrd", {"sizes": "2147483648 2147483648 2147483648"}, vol)
nrrd("huge_product.nrrd", {"sizes": "65536 65536 65536"}, vol)
nrrd("overflow_dims.nrrd", {"sizes": "4 18446744073709551617 4"}, vol)
nrrd("unknown_type.nrrd", {"type": "int128"}, vol)
nrrd("unknown_encoding.nrrd", {"encoding": "bzip2"}, vol)
nrrd("corrupt_gzip.nrrd", {"encoding": "gzip"}, b"\x1f\x8b\x08\x00\0\0\0\0\0\xff" + b"\xde\xad\xbe\xef" * 16)
nrrd("cut_gzip.nrrd", {"encoding": "gzip"}, gzip.compress(bytes(4096), mtime=0)[:20])
nrrd("bad_endian.nrrd", {"type": "short", "endian": "middle"}, vol * 2)
nrrd("no_endian.nrrd", {"type": "short", "endian": None}, vol * 2)
nrrd("spacing_zero.nrrd", {"spacings": "1 0 1"}, vol)
nrrd("spacing_nan.nrrd", {"spacings": "1 nan 1"}, vol)
nrrd("spacing_negative.nrrd", {"spacings": "1 -1 1"}, vol)
nrrd("missing_data.nhdr", {"data file": "nowhere.raw"}, attached=False)
nrrd("no_blank_line.nhdr", {}, attached=False)
w("empty.nrrd", b"")
w("not_nrrd.nrrd", b"P6\n4 4\n255\n" + vol)
w("ramp.raw", vol)
os.mkdir(os.path.join(d, "directory.nrrd"))
def sidecar(name, fields, raw=None):
    j = {"file": "ramp.raw", "dims": [4, 4, 4], "type": "uint8"}
    j.update(fields)
    w(name, raw if raw is not None else json.dumps({k: v for k, v in j.items() if v is not None}))
sidecar("bad_syntax.json", {}, raw='{"file": "ramp.raw", "dims": [4, 4, 4],')
sidecar("not_object.json", {}, raw="[1, 2, 3]")
sidecar("no_dims.json", {"dims": None})
sidecar("two_dims.json", {"dims": [4, 16]})
sidecar("huge_dims.json", {"dims": [2**31, 2**31, 2**31]})
sidecar("negative_dims.json", {"dims": [4, -4, 4]})
sidecar("size_mismatch.json", {"dims": [4, 4, 5]})
sidecar("unknown_type.json", {"type": "complex64"})
sidecar("bad_endian.json", {"type": "int16", "dims": [4, 4, 2], "endian": "middle"})
sidecar("spacing_zero.json", {"spacing": [1, 0, 1]})
sidecar("spacing_negative.json", {"spacing": [1, 1, -2]})
sidecar("spacing_nan.json", {}, raw='{"file": "ramp.raw", "dims": [4, 4, 4], "type": "uint8", "spacing": [1, NaN, 1]}')
sidecar("missing_raw.json", {"file": "nowhere.raw"})
sidecar("file_not_string.json", {"file": 7})
deep = "[" * 400000 + "]" * 400000  # json::dump() of it used to overflow the stack
sidecar("deep_type.json", {}, raw='{"file": "ramp.raw", "dims": [4, 4, 4], "type": %s}' % deep)
PY

for f in "$tmp"/*.nrrd "$tmp"/*.nhdr "$tmp"/*.json "$tmp/ramp.raw" \
         "$tmp/nonexistent.nrrd" "$tmp/volume.xyz"; do
  name=$(basename "$f")
  for cmd in info render; do
    if [ $cmd = info ]; then run info "$f"; else run render "$f" --iso 1 --size 8x8; fi
    what="$cmd $name (exit $rc)"
    lines=$(printf '%s' "$err" | grep -c '')
    if [ $rc -ge 128 ]; then bad "$what: killed by a signal" "$err"
    elif [ $rc -ne 1 ]; then bad "$what: expected exit 1" "$err"
    elif [ "$lines" -ne 1 ]; then bad "$what: expected one stderr line, got $lines" "$err"
    elif [[ $err != "octbench: error: "* ]]; then bad "$what: stderr lacks 'octbench: error: '" "$err"
    elif [[ $err != *"$name"* ]]; then bad "$what: error does not name the file" "$err"
    elif [[ $err == *"cannot allocate"* ]]; then bad "$what: tried to allocate before rejecting" "$err"
    elif [ $cmd = info ] && [ -n "$out" ]; then bad "$what: stdout not empty" "$out"
    else ok; fi
  done
done

run info "$repo/tests/data/bucky.nrrd"
if [ $rc -eq 0 ] && [[ $out == *"32 x 32 x 32"* ]] && [ -z "$err" ]; then ok; else bad "info bucky.nrrd (exit $rc)" "$err"; fi
for args in "--help" "render --help" "info --help"; do
  run $args
  if [ $rc -eq 0 ] && [[ $out == *"Usage"* ]]; then ok; else bad "octbench $args (exit $rc)" "$err"; fi
done
for args in "--no-such-option" "info --no-such-option $repo/tests/data/bucky.nrrd" \
            "render $repo/tests/data/bucky.nrrd --iso 1 --no-such-option" "no-such-command"; do
  run $args
  if [ $rc -ne 0 ] && [ $rc -lt 128 ] && [[ $err == *"--help"* ]]; then ok
  else bad "octbench $args: expected a usage error (exit $rc)" "$err"; fi
done

echo "$pass passed, $fail failed"
[ $fail -eq 0 ]
