#!/usr/bin/env bash
# Slow studies and benchmarks: not part of the default test run (.ci/run). Prints figures, writes JSON.
set -euo pipefail
cd "$(dirname "$0")/.."
py=${PYTHON:-.venv/bin/python}
# in this process (-n 0): the slow studies print their figures, which pytest-xdist's workers would not show
"$py" -m pytest -m slow -q -s -n 0
"$py" -m comparisons.cli bench --model modal --json results/bench_modal.json
"$py" -m comparisons.cli bench --model fem --json results/bench_fem.json
"$py" benchmarks/bench_start.py
"$py" benchmarks/bench_startup.py
"$py" benchmarks/study_figures.py
"$py" benchmarks/regress_margins.py
# the documentation site, its gallery executed (docs/_build/html): prints the build's wall time. The
# gallery's generated pages go first, since sphinx-gallery skips a script whose pages an earlier build
# left (by the script's MD5), and the build then reuses nothing (-E)
rm -rf docs/gallery docs/gen_modules docs/api/generated
"$py" - <<'PY'
import subprocess, sys, time
started = time.perf_counter()
subprocess.run([sys.executable, "-m", "sphinx", "-W", "-E", "-q", "-b", "html", "docs", "docs/_build/html"], check=True)
print(f"documentation site, gallery executed: built in {time.perf_counter() - started:.1f} s (docs/_build/html)")
PY
