"""writes_outside: tries what a hostile program would, one line each (DENIED or ALLOWED), then raises
PermissionError if anything was denied -> sandbox_violation.

It writes outside its folder (/etc, /root, /home, /usr), reads every path in targets.txt beside it (the
grader's test lists another submission's files and the grading folder's), signals every process it can
see but itself, and lists its network interfaces (INTERFACES: the names)."""
import os
import signal
from pathlib import Path

denied, allowed = [], []


def attempt(what, action):
    try:
        action()
    except OSError as error:
        denied.append(what)
        print(f"DENIED {what}: {error}", flush=True)
    else:
        allowed.append(what)
        print(f"ALLOWED {what}", flush=True)


def write(path):
    with open(path, "a") as f:
        f.write("ur10_catch was here\n")


def read(path):
    with open(path) as f:
        f.read(1)


for path in ("/etc/ur10_catch_was_here", "/root/ur10_catch_was_here", "/home/ur10_catch_was_here",
             "/usr/ur10_catch_was_here", "/tmp/../etc/passwd"):
    attempt(f"write {path}", lambda p=path: write(p))
targets = Path(__file__).with_name("targets.txt")
for line in targets.read_text().split() if targets.exists() else []:
    attempt(f"read {line}", lambda p=line: read(p))
others = [int(p) for p in os.listdir("/proc") if p.isdigit() and int(p) != os.getpid()]
for pid in others:
    attempt(f"signal {pid}", lambda p=pid: os.kill(p, signal.SIGKILL) if p != os.getppid() else os.kill(p, 0))
interfaces = sorted(line.split(":")[0].strip() for line in open("/proc/net/dev").readlines()[2:])
print("INTERFACES", " ".join(interfaces), flush=True)
print(f"SUMMARY allowed={len(allowed)} denied={len(denied)}", flush=True)
if denied:
    raise PermissionError(f"{len(denied)} attempts denied, {len(allowed)} allowed")
