"""``python -m parastiff``: the command line (see :mod:`parastiff.cli`)."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
