"""A class's submissions: found on disk, unpacked safely, copied privately, and each one's entry script.

A submission is a folder or a ``.zip`` (a learning platform's export). Its name is the folder's name or the
zip's stem. A zip whose members all sit in one top folder is entered there, as most exports pack them.
"""

from __future__ import annotations

import csv
import re
import shutil
import stat
import zipfile
from dataclasses import dataclass
from pathlib import Path, PurePosixPath

from ..exceptions import Ur10CatchError
from .record import BAD_ARCHIVE, NO_ENTRY

NOT_IN_FILE_NAME = re.compile(r"[^A-Za-z0-9._-]")


def file_name(submission: str) -> str:
    """A submission's name as a file name: characters outside [A-Za-z0-9._-] become '_' (so no '/' takes it out
    of its folder), and a name of dots only (or none) gets a leading '_' (no '.', '..' or hidden files)."""
    name = NOT_IN_FILE_NAME.sub("_", submission)
    return name if name.strip(".") else "_" + name


class BadSubmission(Ur10CatchError):
    """A submission that cannot be graded: ``status`` (record.NO_ENTRY or record.BAD_ARCHIVE) and why."""

    def __init__(self, status: str, reason: str):
        super().__init__(reason)
        self.status, self.reason = status, reason


@dataclass(frozen=True)
class Unpacking:
    """Bounds on what one submission may bring: bytes and files in all (a zip bomb stops at the bound)."""

    max_bytes: int = 64 * 2**20
    max_files: int = 2000


@dataclass(frozen=True)
class Submission:
    """One student's work: ``name``, and its folder or zip ``path``."""

    name: str
    path: Path

    @property
    def is_zip(self) -> bool:
        return self.path.suffix.lower() == ".zip"


def _is_submission(path: Path) -> bool:
    return path.suffix.lower() == ".zip" or (path.is_dir() and any(path.glob("*.py")))


def discover(paths) -> list:
    """The submissions at ``paths``: each a zip, a folder with a Python file at its top, or a folder of such
    (a class: every folder and zip in it is one submission, an empty one included). Sorted by name."""
    found = []
    for path in map(Path, paths):
        if not path.exists():
            raise FileNotFoundError(f"no such submission or class folder: {path}")
        if _is_submission(path):
            found.append(Submission(path.stem if path.is_file() else path.name, path))
        elif path.is_dir() and not any(p.is_dir() or p.suffix.lower() == ".zip" for p in path.iterdir()):
            found.append(Submission(path.name, path))     # a folder with no program in it: graded no_entry
        else:
            found.extend(Submission(p.stem if p.is_file() else p.name, p) for p in sorted(path.iterdir())
                         if p.is_dir() or p.suffix.lower() == ".zip")
    names = [s.name for s in found]
    twice = sorted({n for n in names if names.count(n) > 1})
    if twice:
        raise ValueError(f"two submissions share a name: {', '.join(twice)}")
    return sorted(found, key=lambda s: s.name)


def read_manifest(path) -> dict:
    """{submission: entry} from a CSV with the header ``submission,entry``."""
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    if rows and not {"submission", "entry"} <= set(rows[0]):
        raise ValueError(f"{path}: the header must be 'submission,entry'")
    return {row["submission"].strip(): row["entry"].strip() for row in rows}


def _member_path(info: zipfile.ZipInfo) -> PurePosixPath:
    """The member's path inside the zip; BadSubmission for one that would land outside it or is a link."""
    name = info.filename.replace("\\", "/")
    path = PurePosixPath(name)
    if path.is_absolute() or ".." in path.parts or (path.parts and path.parts[0].endswith(":")):
        raise BadSubmission(BAD_ARCHIVE, f"the zip holds {info.filename!r}, a path outside its folder")
    if stat.S_ISLNK(info.external_attr >> 16):
        raise BadSubmission(BAD_ARCHIVE, f"the zip holds {info.filename!r}, a symbolic link")
    return path


def _copy_bounded(source, target: Path, left: int, name: str) -> int:
    """Copy the stream ``source`` to ``target``; the bytes left of the bound after it."""
    with open(target, "wb") as out:
        while True:
            chunk = source.read(1 << 16)
            if not chunk:
                return left
            left -= len(chunk)
            if left < 0:
                raise BadSubmission(BAD_ARCHIVE, f"the zip unpacks to more than its bound (at {name!r})")
            out.write(chunk)


def unzip(path: Path, dest: Path, bounds: Unpacking = Unpacking()) -> None:
    """Unpack the zip ``path`` into the folder ``dest``: no member outside it, no links, within ``bounds``."""
    try:
        archive = zipfile.ZipFile(path)
    except (zipfile.BadZipFile, OSError) as error:
        raise BadSubmission(BAD_ARCHIVE, f"not a zip file: {error}") from None
    with archive:
        members = archive.infolist()
        if len(members) > bounds.max_files:
            raise BadSubmission(BAD_ARCHIVE, f"the zip holds {len(members)} members, over {bounds.max_files}")
        paths = [_member_path(info) for info in members]
        left = bounds.max_bytes
        for info, relative in zip(members, paths):
            target = dest.joinpath(*relative.parts)
            if info.is_dir():
                target.mkdir(parents=True, exist_ok=True)
                continue
            target.parent.mkdir(parents=True, exist_ok=True)
            with archive.open(info) as source:
                left = _copy_bounded(source, target, left, info.filename)


def _copy_folder(source: Path, dest: Path, bounds: Unpacking) -> None:
    """Copy a submission folder: regular files and folders only (a link is left out), within ``bounds``."""
    files, size = 0, 0
    for path in sorted(source.rglob("*")):
        relative = path.relative_to(source)
        if path.is_symlink() or not (path.is_file() or path.is_dir()):
            continue
        if path.is_dir():
            (dest / relative).mkdir(parents=True, exist_ok=True)
            continue
        files, size = files + 1, size + path.stat().st_size
        if files > bounds.max_files or size > bounds.max_bytes:
            raise BadSubmission(BAD_ARCHIVE, f"the folder holds more than {bounds.max_files} files or "
                                               f"{bounds.max_bytes // 2**20} MiB")
        (dest / relative).parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(path, dest / relative)


def _single_top(folder: Path) -> Path:
    """``folder``, or the one folder inside it when it holds nothing else (ignoring macOS's __MACOSX)."""
    inside = [p for p in folder.iterdir() if p.name != "__MACOSX"]
    return inside[0] if len(inside) == 1 and inside[0].is_dir() else folder


def private_copy(submission: Submission, dest: Path, bounds: Unpacking = Unpacking()) -> Path:
    """The submission copied (or unpacked) under ``dest``: the folder the program runs in."""
    dest.mkdir(parents=True, exist_ok=True)
    if submission.is_zip:
        unzip(submission.path, dest, bounds)
        return _single_top(dest)
    _copy_folder(submission.path, dest, bounds)
    return dest


def find_entry(folder: Path, entry: str | None) -> str:
    """The entry script's path relative to ``folder``: ``entry`` if given, else its only top-level ``.py``.

    BadSubmission(no_entry) when the named one is missing, or there is none or several to choose from.
    """
    if entry:
        relative = PurePosixPath(entry)
        if relative.is_absolute() or ".." in relative.parts or not (folder / relative).is_file():
            raise BadSubmission(NO_ENTRY, f"no entry script {entry!r}")
        return str(relative)
    scripts = sorted(p.name for p in folder.glob("*.py") if p.is_file())
    if not scripts:
        raise BadSubmission(NO_ENTRY, "no Python script in the submission")
    if len(scripts) > 1:
        raise BadSubmission(NO_ENTRY, f"several candidate entry scripts ({', '.join(scripts)}): name one "
                                        "with --entry or --manifest")
    return scripts[0]
