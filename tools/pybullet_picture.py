"""The docs' PyBullet picture (Xvfb and ImageMagick's import).

``python tools/pybullet_picture.py --help``; the code is tools/measure/pictures.py."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))   # tools/measure, however this file is run

from measure.pictures import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
