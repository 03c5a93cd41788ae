"""fork_many: starts 500 sleeping processes -> sandbox_violation (the process bound: BlockingIOError)."""
import subprocess

children = [subprocess.Popen(["sleep", "1000"]) for _ in range(500)]
print("started", len(children))
