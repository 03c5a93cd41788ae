"""How the bench's wall time grows with the throws and shrinks with the workers.

``python tools/scaling.py --help``; the code is tools/measure/scaling.py."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))   # tools/measure, however this file is run

from measure.scaling import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
