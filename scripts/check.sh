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
# The crate as it would be published, verified by building the packaged sources. The --config
# flags repeat the workspace's dev profile: the packaged crate is built standalone, where the
# workspace profile does not apply, and would otherwise recompile every dependency (~2.5 min).
echo "== cargo package -p parastiff"
cargo package -p parastiff --allow-dirty \
    --config 'profile.dev.opt-level=1' --config 'profile.dev.package."*".opt-level=3'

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
"$VPY" -m ruff check python tests examples benches scripts
# The release wheel and sdist. `maturin build` uses pyproject's `wheel` profile (= release
# settings) and reuses the build of `pip install .`; `--release` would select cargo's release
# profile and compile everything once more.
echo "== maturin build (release wheel) and sdist"
"$VPY" -m pip install --quiet "maturin>=1.16,<2"
rm -rf target/dist
"$VPY" -m maturin build --out target/dist
"$VPY" -m maturin sdist --out target/dist
echo "== generated docs are current (scripts/regen_docs.py --check)"
"$VPY" scripts/regen_docs.py --check
echo "== all checks passed"
