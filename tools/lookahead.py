"""How far a two-move lookahead could take the model on exact readings.

``python tools/lookahead.py --help``; the code is tools/measure/lookahead.py."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))   # tools/measure, however this file is run

from measure.lookahead import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
