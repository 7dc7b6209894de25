#!/usr/bin/env bash
# Builds build/tsid-venv: TSID 1.10.0 for tools/bench_controller.py --compare-tsid (benchmark only;
# never installed into the project's .venv, CI never needs it).
#
# Plain `pip install tsid` builds libtsid from source against the newest pin, while the tsid
# bindings wheel was built against pin 4.0.0: the first RobotWrapper call then crashes
# (/work/shared/reference/facts.md).  So: pin and libpinocchio 4.0.0 first, then libtsid built
# against them without build isolation (4-5 min on 2 cores), then the tsid bindings.
set -euo pipefail
cd "$(dirname "$0")/.."
VENV=${1:-build/tsid-venv}
PYTHON=${PYTHON:-python3}
if [ -f "$VENV/.ok" ]; then echo "$VENV is ready"; exit 0; fi
"$PYTHON" -m venv "$VENV"
PIP="$VENV/bin/python -m pip"
$PIP install -q --upgrade pip==26.3
PINS=(pin==4.0.0 libpinocchio==4.0.0 cmeel-boost==1.90.0 eiquadprog==1.3.2 numpy==2.4.6)
# the build requirements of libtsid's sdist (cmeel backend), pinned to the same pinocchio
$PIP install -q "${PINS[@]}" "cmeel[build]==0.62.0" "eiquadprog[build]==1.3.2" "libpinocchio[build]==4.0.0"
echo "building libtsid 1.10.0 against pin 4.0.0 (no build isolation; a few minutes)" >&2
$PIP install -q --no-build-isolation "libtsid==1.10.0" "${PINS[@]}"
$PIP install -q "tsid==1.10.0" "${PINS[@]}"
"$VENV/bin/python" -c "import pinocchio, tsid; assert pinocchio.__version__ == '4.0.0', pinocchio.__version__; print('tsid', tsid.__file__, 'pinocchio', pinocchio.__version__)"
touch "$VENV/.ok"
