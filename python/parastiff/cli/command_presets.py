"""``parastiff presets``: the shipped model presets, one line each."""

from __future__ import annotations

import argparse
from typing import Any

from ..model_source import preset, presets

__all__ = ["add_presets_parser", "cmd_presets"]


def add_presets_parser(sub: Any) -> None:
    """``parastiff presets``."""
    p = sub.add_parser(
        "presets",
        help="list the shipped model presets",
        description="Lists the model presets usable as --model NAME, one line each.",
    )
    p.set_defaults(func=cmd_presets)


def cmd_presets(args: argparse.Namespace) -> int:
    """Runs ``parastiff presets``: one line per preset, ``NAME<TAB>N legs<TAB>title``."""
    for name in presets():
        m = preset(name)
        print(f"{name}\t{len(m.legs)} legs\t{m.name or ''}".rstrip())
    return 0
