#!/usr/bin/env bash
# CI check: the committed thesis tables and plots (results/<card>/thesis/) match
# a fresh regeneration from the bench JSON beside them (analysis/thesis_tables.py
# --check). Runs Debian's /usr/bin/python3, where python3-matplotlib is
# installed (a pyenv python3 on PATH has no matplotlib). Extra arguments go to
# the check, e.g. --require-plots to fail when matplotlib is missing instead of
# leaving the plots out of the comparison.
#   bash scripts/check_tables.sh [--require-plots]
set -euo pipefail
cd "$(dirname "$0")/.."
py=/usr/bin/python3
[ -x "$py" ] || py=python3
status=0
found=0
for dir in results/*/ results/*/run-*/; do  # run-<commit>/: an earlier run on that card (results/README.md)
  [ -d "${dir}thesis" ] || continue
  found=1
  "$py" analysis/thesis_tables.py "${dir%/}" --check "$@" || status=1
done
if [ "$found" = 0 ]; then
  echo "check_tables: no results/<card>/thesis folder" >&2
  exit 1
fi
if [ "$status" != 0 ]; then
  echo "check_tables: regenerate with: $py analysis/thesis_tables.py results/<card>, then commit" >&2
fi
exit "$status"
