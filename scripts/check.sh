#!/usr/bin/env bash
# The project's one test command (see README): lints, Rust tests, bench compilation,
# then the Python package built into its own virtual environment and its tests.
set -euo pipefail
cd "$(dirname "$0")/.."

echo "== cargo fmt --check"
cargo fmt --all -- --check
echo "== cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
echo "== cargo test"
cargo test --workspace
echo "== cargo bench --no-run"
cargo bench --workspace --no-run

# ---- Python package: its own virtual environment, the wheel built by `pip install .` ----
PYTHON=${PYTHON:-python3}
VENV=${PARASTIFF_VENV:-.venv}
echo "== python: virtual environment $VENV"
if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV"
fi
VPY="$VENV/bin/python"
echo "== pip install .[test] (builds the abi3 wheel with maturin)"
"$VPY" -m pip install --quiet --upgrade pip
"$VPY" -m pip install ".[test]"
echo "== pytest"
"$VPY" -m pytest -q
echo "== stubtest"
"$VPY" -m mypy.stubtest parastiff._parastiff
echo "== ruff"
"$VPY" -m ruff check python tests examples benches
echo "== all checks passed"
