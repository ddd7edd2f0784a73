"""The entry point of the command line: the parser of every command, and ``main``.

Exit codes: 0 success, 2 bad input (one-line message on stderr, no traceback, followed for a
TOML syntax error by the offending line of the file and a caret; also when no point of a map
could be computed), 1 I/O error or out of memory (one line ``parastiff: error: out of memory: ...``
for a solver's :class:`~parastiff.OutOfMemoryError`).
"""

from __future__ import annotations

import argparse
import os
import re
import sys
from collections.abc import Sequence
from typing import Any, NoReturn

from .._errors import ParastiffError
from .._parastiff import __version__
from .args import join_negative_values
from .command_map import add_map_parser
from .command_paper import add_paper_parser
from .command_presets import add_presets_parser
from .command_show import add_show_parser
from .command_stiffness import add_stiffness_parser
from .options import VALUE_OPTIONS

__all__ = ["CommandParser", "build_parser", "main"]

#: A value that is a negative number or a list of numbers starting with one.
NEGATIVE_NUMBER = re.compile(r"^-(\d|\.\d|inf\b|nan\b)[\w.+\-,]*$", re.IGNORECASE)


class CommandParser(argparse.ArgumentParser):
    """ArgumentParser whose errors are one line: ``parastiff ...: error: ...``, exit code 2.

    Any negative number (``-1e-3``, ``-.5e-1``, ``-1,0,0``) is a value, never an option:
    argparse's own pattern (``-5``, ``-0.5``) misses exponents, so ``stiffness -1e-3 0.5 0.5``
    would fail. ``_negative_number_matcher`` is argparse's (private, unchanged since Python
    3.2) hook for it; option values are also rewritten by :func:`join_negative_values`.
    """

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self._negative_number_matcher = NEGATIVE_NUMBER

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see '{self.prog} --help')\n")


def build_parser() -> argparse.ArgumentParser:
    """The ``parastiff`` parser: one subcommand per command module."""
    parser = CommandParser(
        prog="parastiff",
        description=(
            "Stiffness analysis of parallel manipulators (VJM and MSA): the paper's Tripteron "
            "built in, any mechanism from a model file or preset (--model). "
            "Units are SI everywhere: m, N, N*m, rad, Pa. Twists [dx,dy,dz,rx,ry,rz] (m, rad) and "
            "wrenches [fx,fy,fz,mx,my,mz] (N, N*m) are in the global frame at the platform point; "
            "'deflection' is the norm of the translation |[dx,dy,dz]| in m."
        ),
        epilog="Start with: parastiff paper --out results",
    )
    parser.add_argument("--version", action="version", version=f"parastiff {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=CommandParser)
    add_paper_parser(sub)
    add_map_parser(sub)
    add_stiffness_parser(sub)
    add_show_parser(sub)
    add_presets_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Runs the CLI with ``argv`` (default ``sys.argv[1:]``); returns the exit code."""
    parser = build_parser()
    argv = join_negative_values(sys.argv[1:] if argv is None else list(argv), VALUE_OPTIONS)
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:  # --help, --version, usage errors (code 2)
        return int(e.code or 0) if not isinstance(e.code, str) else 2
    if getattr(args, "func", None) is None:
        parser.print_help(sys.stderr)
        return 2
    try:
        return int(args.func(args))
    except MemoryError as e:
        # Before ParastiffError: a solver's OutOfMemoryError is both, and exits 1 with its own
        # message ("out of memory: msa-dense could not allocate ..."); numpy's or Python's
        # own MemoryError has no useful message.
        if isinstance(e, ParastiffError):
            print(f"parastiff: error: {' '.join(str(e).split())}", file=sys.stderr)
        else:
            print("parastiff: error: out of memory (ask for fewer points)", file=sys.stderr)
        return 1
    except (ParastiffError, ValueError, OverflowError) as e:
        # OverflowError: an integer too large for the core (--elements-per-link 1e20); its
        # note names the parameter ("while processing 'elements_per_link'").
        text, snippet = str(e), getattr(e, "snippet", None)
        if snippet and text.endswith("\n" + snippet):
            text = text[: -len(snippet) - 1]  # a TOML syntax error: the line and its carets
        else:
            snippet = None
        msg = " ".join(" ".join([text, *getattr(e, "__notes__", ())]).split())
        print(f"parastiff: error: {msg}", file=sys.stderr)
        if snippet:
            print(snippet, file=sys.stderr)
        return 2
    except BrokenPipeError:  # e.g. `parastiff stiffness ... | head`
        sys.stdout = open(os.devnull, "w")  # noqa: SIM115 - silence the flush at exit
        return 1
    except OSError as e:
        print(
            f"parastiff: error: {e.strerror or e}: {e.filename or ''}".rstrip(": "), file=sys.stderr
        )
        return 1
    except KeyboardInterrupt:
        print("parastiff: interrupted", file=sys.stderr)
        return 130
