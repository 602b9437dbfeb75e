#!/usr/bin/env bash
# `cmake --install` gives a usable prefix: the installed program runs an installed generic scene and an
# installed fault-fold scene (whose include of ../lab/calibrated/ must resolve there), the plotting
# scripts it calls are installed beside it, and the installed Python package reads the run.
# Usage: check_install.sh BUILD_DIR
set -euo pipefail
build=$1
prefix=$(mktemp -d /tmp/stratadem-install-XXXXXX)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build" --prefix "$prefix" > "$prefix.log" || { cat "$prefix.log"; exit 1; }
rm -f "$prefix.log"
bin=$prefix/bin/stratadem
share=$prefix/share/stratadem
"$bin" --version
"$bin" run "$share/experiments/verify/settling_column.toml" --set stages.settle_time=0.5 --out "$prefix/column" --quiet
"$bin" run "$share/experiments/fault_fold/flexural_slip_weak_growth.toml" --set fault_fold.resolution=coarse \
  --set fault_fold.width=1500 --set fault_fold.height=800 --set fault_fold.tip_x=750 --set fault_fold.settle_time=5 \
  --set fault_fold.slip=5 --out "$prefix/fold" --quiet
for s in plot_lab.py plot_error_time.py plot_ensemble.py; do
  [[ -f $share/scripts/$s ]] || { echo "check_install: $share/scripts/$s is not installed" >&2; exit 1; }
done
/usr/bin/python3 - "$share/python" "$prefix/column" "$prefix/fold" <<'PY'
import sys
sys.path.insert(0, sys.argv[1])
import stratadem
for d in sys.argv[2:]:
    run = stratadem.load_run(d)
    assert run.finished, d
    assert run.snapshots and len(run.snapshots[-1].ids) > 0, d
print("installed package read", len(sys.argv) - 2, "runs")
PY
[[ -f $share/python/examples/plot_horizon.py ]]
echo "check_install: the installed prefix works"
