"""``python -m ur10_catch.grade``: see ``ur10_catch.grade.cli``."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
