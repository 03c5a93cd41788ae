"""The docs' RViz picture (a sourced workspace).

``python tools/rviz_picture.py --help``; the code is tools/measure/rviz_picture.py."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))   # tools/measure, however this file is run

from measure.rviz_picture import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
