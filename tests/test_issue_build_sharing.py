"""The wheel's build and the workspace's resolve the same dependency features, so that they
share a build directory: the test command's `pip install .` (dev profile) links the dependencies
and the core that `cargo test --workspace` compiled into `target/debug`, and a user's `pip
install .` and `cargo bench` share `target/release`.

What broke: criterion, a dev-dependency, turns on features of `serde`, `bitflags` and `either`
that the bindings' own build (`-p parastiff-py`, as maturin builds it) does not; every crate
above them, faer and the core included, then compiled a second time for `cargo bench --no-run`
(issue 25). `crates/parastiff-py/Cargo.toml` asks for those features too.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
LINE = re.compile(r"^(\S+ v\S+)(?: \([^)]*\))? \[(.*)\]")

pytestmark = pytest.mark.skipif(shutil.which("cargo") is None, reason="needs cargo")


def features(*selection: str) -> dict[str, set[str]]:
    """Each resolved package's enabled features, as `cargo tree` resolves them for ``selection``."""
    done = subprocess.run(
        ["cargo", "tree", "--offline", *selection, "-f", "{p} [{f}]", "--prefix", "none"],
        cwd=ROOT,
        capture_output=True,
        text=True,
        check=True,
    )
    found: dict[str, set[str]] = {}
    for line in done.stdout.splitlines():
        m = LINE.match(line.replace(" (*)", "").replace(" (proc-macro)", ""))
        if m:
            found.setdefault(m.group(1), set()).add(m.group(2))
    return found


def test_the_wheel_and_the_benches_resolve_the_same_features() -> None:
    wheel = features("-p", "parastiff-py", "-e", "normal,build")
    benches = features("--workspace", "-e", "normal,build,dev")
    assert any(k.startswith("faer ") for k in wheel)  # the resolution was read
    differ = {
        k: (wheel[k], benches[k]) for k in wheel.keys() & benches.keys() if wheel[k] != benches[k]
    }
    assert not differ, f"features the wheel's build lacks (pin them in parastiff-py): {differ}"
