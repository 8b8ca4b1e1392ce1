"""Writing an output folder all at once: complete, or left as it was.

A run writes into a hidden staging folder beside the output folder,
``.NAME.PID-xxxxxxxx`` (PID: the writing process), and renames it over NAME at the end.
A run that is killed (SIGKILL, a power cut) leaves its staging folder behind; the next
run into the same parent removes the staging folders of the same output NAME whose
process is gone (and only those: another name's, a live process's, or a folder without
our marker file are left alone).

The output folder the user stands in (``--out .``) is never renamed away: the new files
are moved into it instead.
"""

import contextlib
import errno
import hashlib
import os
import re
import shutil
import signal
import tempfile
from pathlib import Path

from drake_walk.common.errors import InputError

# Every output folder holds this file, so that only our own folders are ever replaced.
MARKER_NAME = ".drake-walk-output"
_MARKER_TEXT = "written by drake-walk; replaced whole on the next run into this folder\n"
# After this line the marker lists what the run wrote, so that a file the user added to
# an output folder later (a scenario, notes) stops the next run from deleting it.
_MARKER_LIST_HEADER = "files:\n"


def _written_names(folder: Path) -> set[str] | None:
    """The names the marker of output folder `folder` lists (None: an older marker
    that lists nothing)."""
    try:
        text = (folder / MARKER_NAME).read_text()
    except (OSError, UnicodeDecodeError):
        return None
    if _MARKER_LIST_HEADER not in text:
        return None
    return set(text.split(_MARKER_LIST_HEADER, 1)[1].splitlines()) | {MARKER_NAME}
# The random part of a staging folder's name (tempfile's own: 8 characters).
_RANDOM_LENGTH = 8
# Room a staging name needs beyond the output name: '.' NAME '.' PID '-' random, with
# the largest PID Linux gives (4194304, 7 digits).
_STAGING_EXTRA = 1 + 1 + 7 + 1 + _RANDOM_LENGTH


def short(path, limit: int = 100) -> str:
    """A path for a message: whole, or its head and tail around '...'."""
    text = os.fspath(path)
    return text if len(text) <= limit else f"{text[:limit // 2]}...{text[-limit // 2:]}"


def output_error(out_dir, error: OSError) -> InputError:
    """An OSError met while writing `out_dir`, as one line that names the path."""
    where = error.filename if error.filename is not None else out_dir
    reason = error.strerror or str(error) or type(error).__name__
    return InputError(f"output folder '{short(out_dir)}': cannot write "
                      f"'{short(where)}': {reason}")


def _name_max(folder: Path) -> int:
    try:
        return os.pathconf(folder, "PC_NAME_MAX")
    except (OSError, ValueError):
        return 255


def staging_stem(name: str, name_max: int = 255) -> str:
    """The part of the staging folders' names that identifies output folder `name`:
    the name itself, or for a name too long to leave room for the staging suffix, its
    head and a hash of the whole (still one stem per name)."""
    if len(name.encode()) + _STAGING_EXTRA <= name_max:
        return name
    digest = hashlib.sha1(name.encode()).hexdigest()[:12]
    head = name.encode()[:max(0, name_max - _STAGING_EXTRA - 13)].decode(errors="ignore")
    return f"{head}~{digest}"


def _is_current_folder_or_above(target: Path) -> bool:
    try:
        here = Path.cwd().resolve()
    except OSError:
        return False
    return here == target or target in here.parents


def check_output_dir(out_dir: str | os.PathLike, keeps_added_files: bool = False
                     ) -> Path:
    """The resolved `out_dir`, or InputError (one line naming the path) if it cannot be
    written: an empty name, a file, a foreign non-empty folder, a missing parent that
    cannot be made (a file on the way, no permission, a read-only or virtual file
    system such as /proc), or a name too long for the file system.

    An earlier output folder that holds files its run did not write (the marker lists
    what it wrote) is refused too, unless the caller copies them over
    (`keeps_added_files`, as `drake-walk report` does).

    Commands call it before any work, so a bad location fails at once and nothing is
    written (the writability probe is a folder made and removed at once)."""
    text = os.fspath(out_dir)
    if text == "":
        raise InputError("output folder '': the name is empty; name a folder "
                         "(e.g. --out results)")
    if "\0" in text:
        raise InputError(f"output folder {text!r}: a name cannot hold a NUL character")
    name_max = _name_max(Path("/"))
    for part in Path(os.path.abspath(text)).parts:
        if len(os.fsencode(part)) > name_max:
            raise InputError(
                f"output folder '{short(text)}': the name '{short(part, 40)}' is "
                f"{len(os.fsencode(part))} bytes long; the file system allows {name_max}")
    try:
        target = Path(text).resolve()
        return _check_resolved(short(text), target, keeps_added_files)
    except RuntimeError as e:  # pathlib's symlink loop
        raise InputError(f"output folder '{short(text)}': {e}") from None
    except OSError as e:
        raise output_error(text, e) from None


def _check_resolved(text: str, target: Path, keeps_added_files: bool) -> Path:
    if target.exists():
        if not target.is_dir():
            raise InputError(f"output folder '{text}' is an existing file: name a "
                             f"new folder or a drake-walk output folder")
        if any(target.iterdir()) and not (target / MARKER_NAME).is_file():
            raise InputError(
                f"output folder '{text}' exists and was not written by drake-walk: "
                f"name a new or empty folder (its contents would be replaced)")
        written = None if keeps_added_files else _written_names(target)
        if written is not None:
            added = sorted(p.name for p in target.iterdir() if p.name not in written)
            if added:
                raise InputError(
                    f"output folder '{text}' holds '{short(added[0], 60)}'"
                    f"{f' and {len(added) - 1} more' if len(added) > 1 else ''}, which "
                    f"drake-walk did not write and the run would delete: move it out or "
                    f"name another folder")
        here = Path.cwd().resolve()
        if target in here.parents:
            raise InputError(
                f"output folder '{text}' holds the folder you are in, which replacing "
                f"it would delete: name another folder")
    # The nearest folder that exists: every missing one is made in it.
    existing = target.parent
    missing = [target.name]
    while not existing.exists():
        missing.append(existing.name)
        existing = existing.parent
    if not existing.is_dir():
        raise InputError(f"output folder '{text}': '{existing}' is a file, not a folder")
    name_max = _name_max(existing)
    for name in missing:
        if len(name.encode()) > name_max:
            raise InputError(
                f"output folder '{text}': the name '{short(name, 40)}' is "
                f"{len(name.encode())} bytes long; the file system allows {name_max}")
    if len(os.fsencode(str(target))) + _STAGING_EXTRA + 1 > os.pathconf(
            existing, "PC_PATH_MAX"):
        raise InputError(f"output folder '{text}': the path is too long for the file "
                         f"system (at most {os.pathconf(existing, 'PC_PATH_MAX')} bytes)")
    # Can we make folders there? Only trying tells (root passes os.access everywhere;
    # /proc and read-only mounts refuse only when asked).
    try:
        probe = tempfile.mkdtemp(prefix=".drake-walk-probe-", dir=existing)
    except OSError as e:
        raise InputError(f"output folder '{text}': cannot create folders in "
                         f"'{existing}': {e.strerror or e}") from None
    os.rmdir(probe)
    return target


def _process_is_gone(pid: int) -> bool:
    if pid <= 0:
        return False
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return True
    except OSError:  # alive, another user's
        return False
    return False


def remove_stale_staging(target: Path) -> list[Path]:
    """Removes the staging folders (and half-swapped backups) that killed runs into
    `target` left beside it; returns them.

    Only folders named ``.STEM.PID-xxxxxxxx`` or ``.STEM.PID-old`` for this target's
    stem, owned by this user, whose PID is no running process, and that are empty or
    hold our marker file. A backup is removed only while `target` itself exists (else
    it is the only copy of the earlier output: it is put back instead)."""
    parent = target.parent
    stem = staging_stem(target.name, _name_max(parent))
    pattern = re.compile(rf"\.{re.escape(stem)}\.(\d+)-([A-Za-z0-9_]{{{_RANDOM_LENGTH}}}|old)")
    removed = []
    try:
        entries = list(parent.iterdir())
    except OSError:
        return removed
    for entry in entries:
        match = pattern.fullmatch(entry.name)
        if not match or entry.is_symlink() or not entry.is_dir():
            continue
        try:
            if entry.stat().st_uid != os.getuid() or not _process_is_gone(
                    int(match.group(1))):
                continue
            if any(entry.iterdir()) and not (entry / MARKER_NAME).is_file():
                continue
            if match.group(2) == "old" and not target.exists():
                os.replace(entry, target)  # the earlier output, back where it was
                continue
        except OSError:
            continue
        shutil.rmtree(entry, ignore_errors=True)
        removed.append(entry)
    return removed


@contextlib.contextmanager
def signals_held():
    """Ctrl-C and SIGTERM wait until the block is done (the swap of two folders)."""
    held = {signal.SIGINT, signal.SIGTERM}
    try:
        old = signal.pthread_sigmask(signal.SIG_BLOCK, held)
    except (AttributeError, ValueError, OSError):  # not the main thread / not POSIX
        old = None
    try:
        yield
    finally:
        if old is not None:
            signal.pthread_sigmask(signal.SIG_SETMASK, old)


@contextlib.contextmanager
def atomic_output_dir(out_dir: str | os.PathLike, keeps_added_files: bool = False):
    """Yields a fresh staging folder; on success it replaces `out_dir` whole.

    Refuses (InputError) an `out_dir` that is a file, or a non-empty folder that holds
    no marker of an earlier drake-walk run, so that nothing of a user's is deleted, and
    any location that cannot be written (see check_output_dir). OS errors while writing
    become one InputError line that names the path.

    Files are written into a temporary sibling folder (same file system, so the final
    rename is atomic). If the body raises, the staging folder is removed and `out_dir`
    is untouched; if it returns, an existing `out_dir` is replaced by the new one. The
    folder the process stands in is not replaced: the new files are moved into it.
    """
    target = check_output_dir(out_dir, keeps_added_files)
    in_place = _is_current_folder_or_above(target)
    try:
        remove_stale_staging(target)
        target.parent.mkdir(parents=True, exist_ok=True)
        stem = staging_stem(target.name, _name_max(target.parent))
        staging = Path(tempfile.mkdtemp(prefix=f".{stem}.{os.getpid()}-",
                                        dir=target.parent))
        os.chmod(staging, 0o755)  # mkdtemp makes it private; outputs are for sharing
        (staging / MARKER_NAME).write_text(_MARKER_TEXT)
    except OSError as e:
        raise output_error(out_dir, e) from None
    try:
        yield staging
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    try:
        names = sorted(p.name for p in staging.iterdir() if p.name != MARKER_NAME)
        (staging / MARKER_NAME).write_text(
            _MARKER_TEXT + _MARKER_LIST_HEADER + "".join(f"{n}\n" for n in names))
        with signals_held():
            if in_place:
                _move_into(staging, target)
            else:
                _swap(staging, target, stem)
    except OSError as e:
        shutil.rmtree(staging, ignore_errors=True)
        raise output_error(out_dir, e) from None


def _swap(staging: Path, target: Path, stem: str) -> None:
    backup = None
    if target.exists():
        backup = target.with_name(f".{stem}.{os.getpid()}-old")
        try:
            os.rename(target, backup)
        except OSError as e:
            if e.errno in (errno.EBUSY, errno.EXDEV):  # a mount point: write into it
                _move_into(staging, target)
                return
            raise
    os.replace(staging, target)
    if backup is not None:
        shutil.rmtree(backup, ignore_errors=True)


def _move_into(staging: Path, target: Path) -> None:
    """The staging folder's files into `target` (empty or an earlier output of ours,
    whose files go first), then the staging folder removed."""
    for item in list(target.iterdir()):
        if item.is_dir() and not item.is_symlink():
            shutil.rmtree(item)
        else:
            item.unlink()
    for item in staging.iterdir():
        os.replace(item, target / item.name)
    staging.rmdir()
