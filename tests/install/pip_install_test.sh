#!/usr/bin/env bash
# `pip install --no-build-isolation .` into a fresh venv (with Debian's site packages for NumPy and
# matplotlib, offline), then the package used from outside the source tree: import, a run, the
# CLI through `python -m pgaccs` and the `pgaccs` script, a plot. Usage: pip_install_test.sh [build dir]
# (the build dir is reused by setup.py; without it, setup.py builds in build/pip).
set -euo pipefail
src="$(cd "$(dirname "$0")/../.." && pwd)"
venv="$(mktemp -d)"; work="$(mktemp -d)"
trap 'rm -rf "$venv" "$work"' EXIT
/usr/bin/python3 -m venv --system-site-packages "$venv"
if [ $# -gt 0 ]; then export PGACCS_CMAKE_BUILD_DIR="$(cd "$1" && pwd)"; fi
(cd "$src" && "$venv/bin/pip" install --no-build-isolation --no-index -q .)
rm -rf "$src/build/lib" "$src"/python/*.egg-info  # setuptools' scratch, not a result
cd "$work"  # nowhere near the source tree
"$venv/bin/python" -c "
import os, pgaccs
assert pgaccs.__file__.startswith('$venv'), pgaccs.__file__
share = os.path.join(os.path.dirname(pgaccs.__file__), 'share', 'pgaccs')
r = pgaccs.run(os.path.join(share, 'scenarios', 'a1_lead_accelerates.toml'), trace=False)
print('pip install: pgaccs', pgaccs.__version__, 'A1 SOC cost', round(r.summary['soc_cost'], 6))
"
"$venv/bin/python" -m pgaccs --version
"$venv/bin/pgaccs" cycle UDDS --vehicle nissan_leaf_40kwh_2022 --out "$work/udds" -q
"$venv/bin/pgaccs" plot "$work/udds" -q
test -f "$work/udds/figures/run.png"
grep -q "\"pgaccs_version\"" "$work/udds/summary.json"
echo "pip install test: passed"
