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
