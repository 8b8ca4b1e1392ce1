"""Writing an output folder all at once: complete, or left as it was."""

import contextlib
import os
import shutil
import tempfile
from pathlib import Path

from drake_walk.errors import InputError

# Every output folder holds this file, so that only our own folders are ever replaced.
MARKER_NAME = ".drake-walk-output"


def check_output_dir(out_dir: str | os.PathLike) -> Path:
    """The resolved `out_dir`, or InputError if writing there would destroy something
    that is not an earlier drake-walk output (a file, a foreign non-empty folder).

    Commands call it before any work, so bad input fails at once."""
    target = Path(out_dir).resolve()
    if target.exists():
        if not target.is_dir():
            raise InputError(f"output folder '{out_dir}' is an existing file: name a "
                             f"new folder or a drake-walk output folder")
        if any(target.iterdir()) and not (target / MARKER_NAME).is_file():
            raise InputError(
                f"output folder '{out_dir}' exists and was not written by drake-walk: "
                f"name a new or empty folder (its contents would be replaced)")
    return target


@contextlib.contextmanager
def atomic_output_dir(out_dir: str | os.PathLike):
    """Yields a fresh staging folder; on success it replaces `out_dir` whole.

    Refuses (InputError) an `out_dir` that is a file, or a non-empty folder that holds
    no marker of an earlier drake-walk run, so that nothing of a user's is deleted.

    Files are written into a temporary sibling folder (same file system, so the final
    rename is atomic). If the body raises, the staging folder is removed and `out_dir`
    is untouched; if it returns, an existing `out_dir` is replaced by the new one.
    """
    target = check_output_dir(out_dir)
    target.parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    os.chmod(staging, 0o755)  # mkdtemp makes it private; outputs are for sharing
    try:
        (staging / MARKER_NAME).write_text("written by drake-walk; replaced whole on the "
                                           "next run into this folder\n")
        yield staging
    except BaseException:
        shutil.rmtree(staging, ignore_errors=True)
        raise
    backup = None
    if target.exists():
        backup = target.with_name(f".{target.name}.old-{os.getpid()}")
        os.replace(target, backup)
    os.replace(staging, target)
    if backup is not None:
        shutil.rmtree(backup, ignore_errors=True)
