#!/usr/bin/env bash
# ctest paraview.xdmf: a short coarse fault-fold run, then its snapshots.xdmf and frames.xdmf opened in
# ParaView's own Python (tests/paraview/check_xdmf.py). Skipped (exit 77) where ParaView is absent;
# .ci/run installs it (Debian's paraview and python3-paraview). Usage: run_check.sh STRATADEM SOURCE_DIR
set -euo pipefail
bin=$1
src=$2
if ! command -v pvbatch >/dev/null || ! pvbatch -c "import paraview.simple" >/dev/null 2>&1; then
  echo "skipped: ParaView's pvbatch with its Python module is not installed (apt-get install paraview python3-paraview; .ci/run does)"
  exit 77
fi
dir=$(mktemp -d /tmp/stratadem-paraview-XXXXXX)
trap 'rm -rf "$dir"' EXIT
"$bin" run "$src/experiments/fault_fold/flexural_slip_weak_growth.toml" --set fault_fold.resolution=coarse \
  --set fault_fold.width=1500 --set fault_fold.height=800 --set fault_fold.tip_x=750 --set fault_fold.settle_time=10 \
  --set fault_fold.slip=30 --set fault_fold.frame_every=4 --set fault_fold.snapshot_every=10 \
  --set fault_fold.growth_interval=5 --set fault_fold.sea_level_offset=60 --out "$dir/run" --quiet
pvbatch "$src/tests/paraview/check_xdmf.py" "$dir/run"
