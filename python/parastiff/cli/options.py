"""The option groups the commands share: the robot, the model, the method and the grid.

Each ``add_*_options`` adds one group to a command's parser; :data:`VALUE_OPTIONS` lists
every option whose value may start with ``-`` (:func:`parastiff.cli.args.join_negative_values`).
The built-in Tripteron's defaults in the help come from the core
(:data:`parastiff.tripteron.TRIPTERON_DEFAULTS`), never written here.
"""

from __future__ import annotations

import argparse

from .._parastiff import MAX_ELEMENTS_PER_LINK, METHODS, SOLVERS
from ..methods import DEFAULT_SOLVER
from ..tripteron import TRIPTERON_DEFAULTS
from .args import elbow, finite, floats, positive_int

__all__ = [
    "DEFAULT_GRID",
    "VALUE_OPTIONS",
    "add_grid_options",
    "add_method_options",
    "add_model_options",
    "add_robot_options",
]

#: Options whose value may start with "-" (``--force -1000,0,0``): see ``join_negative_values``.
VALUE_OPTIONS: tuple[str, ...] = (
    "--force",
    "--wrench",
    "--worst",
    "--box",
    "--rpy",
    "--at",
    "--x",
    "--y",
    "--z",
    "--link-lengths",
    "--diameter",
    "--young-modulus",
    "--shear-modulus",
    "--actuator-stiffness",
    "--elbow",
    "--singularity-tolerance",
    "--scale",
    "--grid",
    "--elements-per-link",
)

#: ``--grid``'s default: points per axis.
DEFAULT_GRID = 21


def _number(v: float) -> str:
    """A default as the help writes it: ``0.15``, ``7e10``, ``1e-6``."""
    text = f"{v:g}"
    if "e" in text:
        mantissa, exponent = text.split("e")
        text = f"{mantissa}e{int(exponent)}"
    return text


def add_robot_options(p: argparse.ArgumentParser) -> None:
    """The built-in Tripteron's keywords (``--link-lengths``, ``--diameter``, ...)."""
    d = TRIPTERON_DEFAULTS
    g = p.add_argument_group(
        "robot parameters of the built-in Tripteron (without --model; SI units; defaults: the "
        "paper's robot, same names as the Python keywords)"
    )
    g.add_argument(
        "--link-lengths",
        type=floats(2, "--link-lengths"),
        metavar="L1,L2",
        help=f"link lengths l1,l2 in m (default {','.join(map(_number, d['link_lengths']))})",
    )
    g.add_argument(
        "--diameter",
        type=finite,
        metavar="M",
        help=f"link diameter in m (default {_number(d['diameter'])})",
    )
    g.add_argument(
        "--young-modulus",
        type=finite,
        metavar="PA",
        help=f"Young's modulus E in Pa (default {_number(d['young_modulus'])})",
    )
    g.add_argument(
        "--shear-modulus",
        type=finite,
        metavar="PA",
        help=f"shear modulus G in Pa (default {_number(d['shear_modulus'])})",
    )
    g.add_argument(
        "--actuator-stiffness",
        type=finite,
        metavar="N/M",
        help="prismatic actuator stiffness k_a in N/m (default "
        f"{_number(d['actuator_stiffness'])})",
    )
    branches = {1: "+1 (sin q2 > 0, default) or -1", -1: "+1 (sin q2 > 0) or -1 (default)"}
    g.add_argument(
        "--elbow", type=elbow, metavar="+1|-1", help=f"elbow branch: {branches[d['elbow']]}"
    )
    g.add_argument(
        "--elements-per-link",
        type=positive_int,
        metavar="N",
        help=(
            f"MSA beam elements per link, 1 to {MAX_ELEMENTS_PER_LINK} (default "
            f"{d['elements_per_link']}; does not change the result)"
        ),
    )
    g.add_argument(
        "--singularity-tolerance",
        type=finite,
        metavar="TOL",
        help=(
            "a leg is singular when |sin q2| <= TOL (default "
            f"{_number(d['singularity_tolerance'])})"
        ),
    )


def add_model_options(p: argparse.ArgumentParser, *, rpy: bool = True) -> None:
    """``--model`` (a file or a preset) and, with ``rpy``, ``--rpy``."""
    p.add_argument(
        "--model",
        metavar="PATH_OR_PRESET",
        help="a model file (docs/model-format.md) or a preset name (see 'parastiff presets'); "
        "default: the paper's Tripteron with the robot options below",
    )
    if rpy:
        p.add_argument(
            "--rpy",
            type=floats(3, "--rpy"),
            metavar="R,P,Y",
            help="platform orientation, roll,pitch,yaw in rad (URDF convention, models only; "
            "default: the model's [workspace] rpy)",
        )


def add_method_options(p: argparse.ArgumentParser) -> None:
    """``--method`` (the core's ``METHODS``) and ``--solver`` (its ``SOLVERS``)."""
    p.add_argument(
        "--method",
        choices=METHODS,
        default="vjm",
        help="stiffness model: virtual joints (vjm, default) or matrix structural analysis (msa)",
    )
    p.add_argument(
        "--solver",
        choices=SOLVERS,
        default=None,
        help=f"linear solver of MSA (only with --method msa; default: {DEFAULT_SOLVER}, the "
        "core's, which condenses each serial leg like VJM)",
    )


def add_grid_options(p: argparse.ArgumentParser, *, default_n: int = DEFAULT_GRID) -> None:
    """``--grid``, ``--box``, ``--paper-grid`` and ``--x/--y/--z``."""
    g = p.add_argument_group("grid (m; the boundary of the range is included)")
    g.add_argument(
        "--grid",
        type=positive_int,
        default=default_n,
        metavar="N",
        help=f"points per axis over the region (default {default_n}, i.e. {default_n**3} "
        "points); the region is --box, else the model's [workspace], else the 1 m cube of the "
        "built-in Tripteron",
    )
    g.add_argument(
        "--box",
        type=floats(6, "--box"),
        metavar="XMIN,XMAX,YMIN,YMAX,ZMIN,ZMAX",
        help="the region in m (overrides the model's [workspace])",
    )
    g.add_argument(
        "--paper-grid",
        action="store_true",
        help="the authors' interior grid 0.1..0.9 m, 9 points per axis (overrides --grid)",
    )
    for ax in "xyz":
        g.add_argument(
            f"--{ax}",
            type=floats(None, f"--{ax}"),
            metavar="LO,HI[,N]",
            help=f"range of {ax} in m, optionally with its number of points (overrides the "
            "region along this axis)",
        )
