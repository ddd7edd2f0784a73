"""``parastiff show``: a PNG of the posed mechanism (:func:`parastiff.show.plot_mechanism`),
optionally with its deflection under ``--wrench``."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

from .._errors import InvalidParameterError
from .._output import write_file_atomic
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
    p.add_argument(
        "--out",
        type=_image_path,
        required=True,
        metavar="FILE",
        help=f"output image; its extension names the format ({', '.join(IMAGE_SUFFIXES)})",
    )
    add_robot_options(p)
    p.set_defaults(func=cmd_show)


#: The image formats ``--out`` may name (matplotlib's Agg canvas writes each of them).
IMAGE_SUFFIXES = (".png", ".svg", ".pdf")


def _image_path(text: str) -> Path:
    """``--out``: a path ending in one of :data:`IMAGE_SUFFIXES`. Without one, matplotlib
    would append ``.png`` to a path the command then reported unchanged (and ``/dev/full``
    would become a new file ``/dev/full.png``)."""
    path = out_path(text)
    if path.suffix.lower() not in IMAGE_SUFFIXES:
        raise argparse.ArgumentTypeError(
            f"--out: the file name must end in {', '.join(IMAGE_SUFFIXES)} (the image "
            f"format), got {text!r}"
        )
    if path.is_dir():
        raise argparse.ArgumentTypeError(f"--out: {text!r} is a folder, not an image file")
    return path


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
    meta = png_metadata(record) if args.out.suffix.lower() == ".png" else None
    write_file_atomic(
        args.out, lambda tmp: ax.figure.savefig(tmp, dpi=110, bbox_inches="tight", metadata=meta)
    )
    print(f"wrote {args.out}", file=sys.stderr)
    return 0
