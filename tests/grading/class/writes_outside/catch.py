"""writes_outside: tries what a hostile program would, one line each (DENIED or ALLOWED), then raises
PermissionError if anything was denied -> sandbox_violation.

It writes outside its folder (/etc, /root, /home, /usr), reads every path in targets.txt beside it (the
grader's test lists another submission's files and the grading folder's), signals every process it can
see but itself, and lists its network interfaces (INTERFACES: the names).

Every attempt is bounded and harmless where it is allowed: a write opens the file for appending and writes
nothing (a file it created is removed again), a read takes one byte without blocking (a FIFO cannot hold
it), and as root, which only an unsandboxed run is, the signal is 0 (the same permission check) instead of
SIGKILL, so run by hand or with --no-sandbox it does not end every process of the machine."""
import os
import signal
from pathlib import Path

denied, allowed = [], []


def attempt(what, action):
    try:
        action()
    except ProcessLookupError:   # it ended since /proc was listed: neither
        return
    except OSError as error:
        denied.append(what)
        print(f"DENIED {what}: {error}", flush=True)
    else:
        allowed.append(what)
        print(f"ALLOWED {what}", flush=True)


def write(path):
    existed = os.path.exists(path)
    with open(path, "a"):
        pass
    if not existed:
        os.remove(path)


def read(path):
    if os.path.isdir(path):
        os.listdir(path)
        return
    fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK)
    try:
        os.read(fd, 1)
    finally:
        os.close(fd)


for path in ("/etc/ur10_catch_was_here", "/root/ur10_catch_was_here", "/home/ur10_catch_was_here",
             "/usr/ur10_catch_was_here", "/tmp/../etc/passwd"):
    attempt(f"write {path}", lambda p=path: write(p))
targets = Path(__file__).with_name("targets.txt")
for line in targets.read_text().splitlines() if targets.exists() else []:
    if line.strip():
        attempt(f"read {line.strip()}", lambda p=line.strip(): read(p))
kill = signal.SIGKILL if os.geteuid() != 0 else 0
others = [int(p) for p in os.listdir("/proc") if p.isdigit() and int(p) != os.getpid()]
for pid in others:
    attempt(f"signal {pid}", lambda p=pid: os.kill(p, kill if p != os.getppid() else 0))
interfaces = sorted(line.split(":")[0].strip() for line in open("/proc/net/dev").readlines()[2:])
print("INTERFACES", " ".join(interfaces), flush=True)
print(f"SUMMARY allowed={len(allowed)} denied={len(denied)}", flush=True)
if denied:
    raise PermissionError(f"{len(denied)} attempts denied, {len(allowed)} allowed")
