"""The sandbox of one submission's run: bubblewrap (Debian's ``bubblewrap``) around its whole graph.

Inside: the file system read-only (each entry of / bound on the sandbox's own root, so a closed "/" of a
chroot does not lock the program out; a closed folder above what the graph runs from covered, and that
bound again alone), but for a private /tmp, a private /home (the program's home is a tmpfs of
its disk bound there) and the run's own folder; the grader's output folder and the class's submissions
hidden under empty tmpfs; private network (loopback only), process, IPC and host-name namespaces; the whole
tree killed when the sandbox's first process ends (``--die-with-parent``, and the PID namespace ending with
its init). The supervisor keeps the capabilities it needs to mount the program's tmpfs, hand it its uid and
end its processes; the program runs under an unprivileged uid of its own with none.
"""

from __future__ import annotations

import functools
import os
import shutil
import stat
import subprocess
import sys
from pathlib import Path

from ..exceptions import Ur10CatchError

WORK = "/run/grading"      # the run's folder inside the sandbox (on its private /run)
PROGRAM_HOME = "/home/student"
UID_BASE = 200000          # the program's uid is UID_BASE + the worker's slot: no two parallel runs share one
SUPERVISOR_CAPS = ("CAP_SETUID", "CAP_SETGID", "CAP_SYS_ADMIN", "CAP_CHOWN", "CAP_FOWNER", "CAP_KILL",
                   "CAP_DAC_OVERRIDE", "CAP_SYS_RESOURCE")


# In a chroot (a build machine, a CI container) "/" is no mount point and bwrap cannot make it a slave; in a
# mount namespace of its own, / bound onto a folder and entered with chroot is one. The folder only ever
# holds that bind, private to the namespace.
ROOT_BIND = "/tmp/ur10_catch_root"
IN_ROOT_BIND = ["unshare", "--mount", "--propagation", "unchanged", "sh", "-c",
                f'mount --rbind / {ROOT_BIND} && mount --make-rprivate {ROOT_BIND} && exec chroot {ROOT_BIND} "$@"',
                "sh"]
TRIAL = ["bwrap", "--ro-bind", "/", "/", "--dev", "/dev", "--proc", "/proc", "--unshare-net", "--unshare-pid",
         "--die-with-parent", "true"]


class SandboxUnavailable(Ur10CatchError):
    """bubblewrap cannot run here; the message says why and what to do."""


@functools.lru_cache(maxsize=None)
def entry_words() -> tuple:
    """What goes before ``bwrap`` here: nothing, or IN_ROOT_BIND in a chroot. SandboxUnavailable, with the
    reason, where no sandbox can be made: not root, no bwrap, or bwrap failing both ways."""
    if os.geteuid() != 0:
        raise SandboxUnavailable("the sandbox needs root (it gives each program a uid of its own): run the "
                                 "grader with sudo, or pass --no-sandbox to run programs unconfined")
    if shutil.which("bwrap") is None:
        raise SandboxUnavailable("the sandbox needs bubblewrap: apt-get install bubblewrap (make setup does), "
                                 "or pass --no-sandbox")
    errors = []
    for words in ((), tuple(IN_ROOT_BIND)):
        if words:
            os.makedirs(ROOT_BIND, exist_ok=True)
        trial = subprocess.run([*words, *TRIAL], capture_output=True, text=True, stdin=subprocess.DEVNULL)
        if trial.returncode == 0:
            return words
        errors.append(trial.stderr.strip())
    raise SandboxUnavailable(f"bubblewrap cannot make a sandbox here: {'; '.join(errors)} (or pass --no-sandbox)")


def check() -> None:
    """Refuse, with the reason, where the sandbox cannot be made (entry_words)."""
    entry_words()


PRIVATE = ("/tmp", "/home", "/run")     # each an empty tmpfs of the sandbox's own
NOT_BOUND = ("/dev", "/proc", *PRIVATE)


def needed_paths() -> list:
    """The folders the graph runs from, outermost only: the interpreter's prefixes, this package's folder,
    the workspaces and paths of CMAKE_PREFIX_PATH, ROS_PACKAGE_PATH and PYTHONPATH."""
    raw = [sys.prefix, sys.base_prefix, str(Path(__file__).resolve().parents[2])]
    for variable in ("CMAKE_PREFIX_PATH", "ROS_PACKAGE_PATH", "PYTHONPATH"):
        raw += os.environ.get(variable, "").split(os.pathsep)
    found = {Path(p).resolve() for p in raw if p and Path(p).exists()} - {Path("/")}
    return sorted(p for p in found if not any(q in p.parents for q in found))


def _open_to_all(folder: Path) -> bool:
    return bool(folder.stat().st_mode & stat.S_IXOTH)


def _closed_ancestors(paths) -> list:
    """Per needed path, the outermost folder above it (never /) that others may not enter: the program's
    uid could not reach the path through it, so the sandbox covers it and binds the path again alone."""
    closed = set()
    for path in paths:
        above = [a for a in reversed(path.parents) if a != Path("/")]
        first = next((a for a in above if not _open_to_all(a)), None)
        if first is not None:
            closed.add(first)
    return sorted(c for c in closed if not any(o in c.parents for o in closed))


def _root_words() -> list:
    """Each entry of the real / on the sandbox's root, read-only (symbolic links as links); the private
    folders empty."""
    words = []
    for name in sorted(os.listdir("/")):
        path = "/" + name
        if path in NOT_BOUND:
            continue
        if os.path.islink(path):
            words += ["--symlink", os.readlink(path), path]
        else:
            words += ["--ro-bind", path, path]
    for path in PRIVATE:
        words += ["--tmpfs", path]
    return words


def command(run_dir: Path, hidden, inner: list) -> list:
    """The bwrap command line that runs ``inner`` in the sandbox of the run in ``run_dir`` (seen at WORK),
    with each folder of ``hidden`` (the grader's output, the class's submissions) covered by an empty tmpfs."""
    needed = needed_paths()
    words = [*entry_words(), "bwrap", *_root_words(), "--dev", "/dev", "--proc", "/proc"]
    for folder in _closed_ancestors(needed):
        words += ["--tmpfs", str(folder)]
        words += [w for path in needed if folder in path.parents for w in ("--ro-bind", str(path), str(path))]
    for folder in sorted({str(Path(h).resolve()) for h in hidden}):
        words += ["--tmpfs", folder]
    words += ["--bind", str(run_dir), WORK, "--chdir", WORK,
              "--unshare-net", "--unshare-pid", "--unshare-ipc", "--unshare-uts", "--hostname", "ursim",
              "--die-with-parent", "--new-session", "--cap-drop", "ALL"]
    for cap in SUPERVISOR_CAPS:
        words += ["--cap-add", cap]
    return [*words, "--", *inner]
