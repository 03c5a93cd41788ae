"""printer: prints a 1000-character line without end -> sandbox_violation (the output bound: SIGXFSZ)."""
line = "x" * 1000
while True:
    print(line)
