"""``parastiff show``: a PNG of the posed mechanism (:func:`parastiff.show.plot_mechanism`),
optionally with its deflection under ``--wrench``."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from .._errors import InvalidParameterError
from ..report_text import point_text
from ..show import VIEWS, view_angles
from .args import floats, out_path, positive_finite
from .options import add_method_options, add_model_options, add_robot_options
from .records import png_metadata, robot_title
from .robot_args import load_robot, method_kwargs, orientation, rpy_text

__all__ = ["add_show_parser", "cmd_show"]


def add_show_parser(sub: Any) -> None:
    """``parastiff show``."""
    p = sub.add_parser(
        "show",
        help="draw the posed mechanism (PNG)",
        description=(
            "Draws the mechanism posed at --at (legs, beams as thick lines, each joint as a "
            "marker by type: revolute, prismatic, universal, spherical, elastic ones filled; "
            "prismatic travel dashed; the platform polygon through the attachment points; axes "
            "in m; the orientation in the title). With --wrench, also the platform deflection "
            "and the deflected platform (dashed), exaggerated by --scale (the scale is in the "
            "legend)."
        ),
    )
    add_model_options(p)
    p.add_argument(
        "--at", type=floats(3, "--at"), required=True, metavar="X,Y,Z", help="platform point, m"
    )
    p.add_argument(
        "--wrench",
        type=floats(6, "--wrench"),
        metavar="FX,FY,FZ,MX,MY,MZ",
        help="draw the deflection under this wrench (N, N*m)",
    )
    p.add_argument(
        "--scale",
        type=positive_finite("scale"),
        metavar="S",
        help="exaggeration of the deflection (default: 20%% of the mechanism's size)",
    )
    p.add_argument(
        "--view",
        type=_view,
        metavar="NAME|AZ,EL",
        help=f"view: {', '.join(VIEWS)}, or azimuth,elevation in degrees (elevation in "
        "[-90, 90]; default: matplotlib's -60,30)",
    )
    add_method_options(p)
    p.add_argument("--out", type=out_path, required=True, metavar="PNG", help="output image")
    add_robot_options(p)
    p.set_defaults(func=cmd_show)


def _view(text: str) -> str | tuple[float, float]:
    """``--view``: a name of ``show.VIEWS`` (kept, for its projection) or ``AZ,EL`` degrees."""
    try:
        angles = view_angles(text)
    except InvalidParameterError as e:
        raise argparse.ArgumentTypeError(f"--view: {e.reason}, got {text!r}") from None
    return text.strip().lower() if text.strip().lower() in VIEWS else angles


def cmd_show(args: argparse.Namespace) -> int:
    """Runs ``parastiff show``."""
    from ..show import plot_mechanism  # matplotlib: only when drawing

    robot, record = load_robot(args)
    ax = plot_mechanism(
        robot,
        args.at,
        orientation=orientation(args, record),
        wrench=args.wrench,
        scale=args.scale,
        view=args.view,
        **method_kwargs(args),
    )
    ax.set_title(f"{robot_title(record)} at {point_text(args.at)} m{rpy_text(args, robot, record)}")
    args.out.parent.mkdir(parents=True, exist_ok=True)
    ax.figure.savefig(args.out, dpi=110, bbox_inches="tight", metadata=png_metadata(record))
    print(f"wrote {args.out}", file=sys.stderr)
    return 0
