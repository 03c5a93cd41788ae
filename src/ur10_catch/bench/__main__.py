"""``python -m ur10_catch.bench``: see ``ur10_catch.bench`` for the options and the JSON schema."""

import sys

from .cli import main

if __name__ == "__main__":
    sys.exit(main())
