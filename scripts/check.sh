#!/usr/bin/env bash
# The project's one test command (see README): lints, Rust tests, the package as published, then
# the Python package built into its own virtual environment and its tests, the benches' build and
# the sdist.
#
# Build time is most of its time, so every step builds into one directory, `target/debug`, and
# reuses an earlier step's build (Cargo.toml's profile notes): clippy's checked dependencies for
# the packaged crate; `cargo test`'s dependencies and core for the wheel (built by `pip install .`
# with cargo's dev profile here; a user's `pip install .` builds the release profile) and for the
# benches (`cargo bench` builds them in release; here they are built, not timed). Every step
# prints its wall time; the last line sums them.
set -euo pipefail
cd "$(dirname "$0")/.."

# A cold build gains nothing from incremental compilation's bookkeeping; a developer's rerun of
# this script recompiles only the changed crates either way. Set CARGO_INCREMENTAL=1 to keep it.
export CARGO_INCREMENTAL=${CARGO_INCREMENTAL:-0}

# CPU seconds (user + system) of every finished child of this shell, from bash's `times`, into
# CPU_NOW. `times` must run in this shell: in a pipeline or a `$(...)` it would report a
# subshell's children, none of them ours.
TIMES_FILE=$(mktemp)
PACKAGED=""  # the unpacked crate of the packaging step, removed on any exit
trap 'rm -rf "$TIMES_FILE" ${PACKAGED:+"$PACKAGED"}' EXIT
children_cpu() {
    times > "$TIMES_FILE"
    CPU_NOW=$(tail -n 1 "$TIMES_FILE" | awk '{
        s = 0
        for (i = 1; i <= 2; i++) { split($i, a, "m"); sub("s", "", a[2]); s += a[1] * 60 + a[2] }
        printf "%d", s
    }')
}
START=$SECONDS
STEP=""
step() {
    children_cpu
    if [ -n "$STEP" ]; then
        echo "   ($STEP: $((SECONDS - STEP_START)) s wall, $((CPU_NOW - STEP_CPU)) s CPU)"
    fi
    STEP=$1
    STEP_START=$SECONDS
    STEP_CPU=$CPU_NOW
    [ "$1" = done ] || echo "== $1"
}

step "cargo fmt --check"
cargo fmt --all -- --check
# The core's folders are layers: no import goes up one, no circle between them (ARCHITECTURE.md).
step "layers of the core (scripts/check_layers.py)"
"${PYTHON:-python3}" scripts/check_layers.py
step "cargo clippy"
cargo clippy --workspace --all-targets -- -D warnings
# The API docs, as docs.rs would build them: a broken intra-doc link, an unclosed HTML tag or a
# bare URL in a doc comment is an error, not a warning nobody reads. The whole workspace (the
# bindings' and the benches' docs too), because `--workspace` resolves the features as clippy
# did and so reuses its checked dependencies (7 s); `-p parastiff` alone checked them again
# (about 80 s wall).
step "cargo doc --workspace --no-deps (RUSTDOCFLAGS=-D warnings)"
RUSTDOCFLAGS="-D warnings" cargo doc --workspace --no-deps
# The core's unit tests (its libtest harness: the whole library compiled again, with 52 tests)
# at opt-level 0, where they compile in a twentieth of the time and run in 3 s instead of 0.4 s;
# at opt-level 1 that compile was the test command's longest step. `--lib` builds nothing that
# the integration tests link: the library they use stays at the dev profile's opt-level 1.
# Every selection below keeps `--workspace`, so that cargo resolves the features once and every
# step shares the dependencies it compiled (`-p parastiff` alone resolves 8 of them differently).
step "cargo test --lib (the unit tests, the core at opt-level 0)"
cargo test --workspace --lib --config 'profile.test.package.parastiff.opt-level=0'
step "cargo test (the integration tests and doctests)"
cargo test --workspace --test '*'
cargo test --workspace --doc
# The crate as it would be published: packaged (the file list, the rewritten manifest, the lock
# file), then its packaged sources checked with every target (`cargo check --all-targets`): a
# file the package lacks fails it as the build `cargo package` verifies with would, without
# compiling the library a third time. The check runs in a copy of the workspace whose core is the
# unpacked crate (the other members copied beside it): standalone, the workspace's features (8
# dependencies resolve differently without the other members) and profiles would not apply, and
# every dependency would be checked anew (105 s of CPU); here they are clippy's.
step "cargo package -p parastiff (--no-verify), then cargo check of the packaged sources"
cargo package -p parastiff --allow-dirty --no-verify
read -r TARGET_DIR VERSION < <(cargo metadata --format-version 1 --no-deps | "${PYTHON:-python3}" -c \
    'import json, sys; m = json.load(sys.stdin); v = next(p["version"] for p in m["packages"] if p["name"] == "parastiff"); print(m["target_directory"], v)')
PACKAGED=$(mktemp -d)
cp Cargo.toml Cargo.lock "$PACKAGED/"
mkdir "$PACKAGED/crates"
cp -R crates/parastiff-py "$PACKAGED/crates/"
cp -R benches "$PACKAGED/"
tar -xzf "$TARGET_DIR/package/parastiff-$VERSION.crate" -C "$PACKAGED/crates"
mv "$PACKAGED/crates/parastiff-$VERSION" "$PACKAGED/crates/parastiff"
CARGO_TARGET_DIR="$TARGET_DIR" \
    cargo check --manifest-path "$PACKAGED/Cargo.toml" --workspace --all-targets --locked
rm -rf "$PACKAGED"
PACKAGED=""

# ---- Python package: its own virtual environment, the wheel built by `pip install .` ----
PYTHON=${PYTHON:-python3}
VENV=${PARASTIFF_VENV:-.venv}
step "python: virtual environment $VENV"
if [ ! -x "$VENV/bin/python" ]; then
    "$PYTHON" -m venv "$VENV"
fi
VPY="$VENV/bin/python"
"$VPY" -m pip install --quiet --upgrade pip
# The wheel in cargo's dev profile: it links the core and the dependencies that `cargo test`
# compiled (tests/test_issue_build_sharing.py keeps their features the same), so only pyo3,
# numpy and the bindings compile; the release profile would compile everything again (about
# 400 s of CPU) to run the tests 7 % faster.
step "pip install .[test] (builds the abi3 wheel with maturin, cargo's dev profile)"
MATURIN_PEP517_ARGS="--profile dev" "$VPY" -m pip install ".[test]"
step "pytest"
"$VPY" -m pytest -q
# The examples in the package's docstrings, run against the installed wheel: `--pyargs` imports
# `parastiff` from the virtual environment (the source tree, python/parastiff, lacks the
# compiled `_parastiff`), and `--doctest-modules` collects every module's examples.
step "pytest --doctest-modules (the package's docstring examples)"
"$VPY" -m pytest -q --doctest-modules --pyargs parastiff
step "stubtest"
"$VPY" -m mypy.stubtest parastiff._parastiff
step "ruff"
"$VPY" -m ruff check python tests examples benches scripts build_backend
# The criterion benches compile and link, in the test profile (`cargo bench` builds release).
step "cargo test --benches --no-run (the benches' build)"
cargo test --workspace --benches --no-run
step "maturin sdist"
"$VPY" -m pip install --quiet "maturin>=1.16,<2"
rm -rf target/dist
"$VPY" -m maturin sdist --out target/dist
step "generated docs are current (scripts/regen_docs.py --check)"
"$VPY" scripts/regen_docs.py --check
step "done"
children_cpu
echo "== all checks passed in $((SECONDS - START)) s wall, $CPU_NOW s CPU"
