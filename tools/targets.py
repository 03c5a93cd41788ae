"""The model strategy against its four target cells (profile x sensor noise).

``python tools/targets.py --help``; the code is tools/measure/targets.py."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))   # tools/measure, however this file is run

from measure.targets import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
