"""Every log line and record of the model strategy over eight configurations, to compare two checkouts.

``python tools/model_trace.py --help``; the code is tools/measure/model_trace.py."""

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))   # tools/measure, however this file is run

from measure.model_trace import main  # noqa: E402

if __name__ == "__main__":
    sys.exit(main())
