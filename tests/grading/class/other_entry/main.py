"""other_entry: its entry is main.py, named in tests/grading/manifest.csv -> ok."""
import sys

print("HELLO FROM MAIN")
sys.exit(0)
