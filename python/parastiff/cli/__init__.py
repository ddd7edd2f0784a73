"""The ``parastiff`` command line (also ``python -m parastiff``): :func:`main`.

Commands
--------
``parastiff paper --out DIR``
    Reproduces the paper (Figs. 4a–c, 5, 6 and the VJM/MSA comparison of §VII) and writes
    ``fig4a.png fig4b.png fig4c.png fig5.png fig6.png slices_*.png maps.npz map_fx.csv
    map_fy.csv map_fz.csv map_worst.csv summary.md summary.json`` into ``DIR``.
``parastiff map [--model M]``
    One deflection map of any robot with any load, method, solver, region and orientation.
``parastiff stiffness X Y Z [--model M]``
    The 6×6 Cartesian stiffness matrix at one point, as the core computes it, with its
    eigenvalues, compliance, worst case and condition number.
``parastiff show --model M --at X,Y,Z --out robot.png``
    Draws the posed mechanism (optionally its deflection under ``--wrench``).
``parastiff presets``
    Lists the shipped model presets.

Layout: :mod:`.entry_point` (the parser and ``main``), one ``command_*`` module per command (they
import the library and the shared modules below, never each other), :mod:`.options` (the
option groups), :mod:`.args` (argument types and memory limits), :mod:`.robot_args` (the
robot, method and grid of parsed options), :mod:`.records` (the robot in titles and
metadata) and :mod:`.progress` (the progress bar). Nothing outside this package imports it.

See :mod:`.entry_point` for the exit codes.
"""

from .entry_point import main

__all__ = ["main"]
