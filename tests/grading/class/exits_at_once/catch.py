"""exits_at_once: ends at once with status 0 -> ok, nothing caught."""
import sys

sys.exit(0)
