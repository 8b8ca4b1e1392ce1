"""The sweep folder: an incremental store of finished trials, and its consolidation.

The project's output folders are otherwise written whole or not at all
(`drake_walk.runs.output_folder`). A sweep cannot be: its point is to keep every finished trial
when it is killed. So a sweep folder is an incremental store:

- `trials/<trial id>.parquet`: one file per finished trial, one row, written to a
  temporary name and renamed into place (a file there is always complete; a kill
  mid-write leaves a `.tmp` that the next run ignores and removes);
- `manifest.json` and `campaign.yaml`: which campaign last ran here and how;
- `results.parquet`, `cells.parquet`, `summary.md`, `*.png`: the consolidation,
  rewritten at the end of every run, each file atomically (temporary name, rename).

A rerun with the same `--out` reads `trials/` and runs only the trials missing there.
The folder holds the output marker, so only drake-walk folders are ever written into.
"""

import json
import os
from pathlib import Path

import pandas as pd

from drake_walk.runs.output_folder import MARKER_NAME, check_output_dir

TRIALS = "trials"
RESULTS = "results.parquet"
CELLS = "cells.parquet"
MANIFEST = "manifest.json"


def atomic_write_bytes(path: Path, data: bytes) -> None:
    temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    temporary.write_bytes(data)
    os.replace(temporary, path)


def atomic_write_text(path: Path, text: str) -> None:
    atomic_write_bytes(path, text.encode())


class TrialStore:
    """Finished trials, one parquet file each, in `folder/trials/`."""

    def __init__(self, folder: str | os.PathLike):
        self.folder = check_output_dir(folder)
        self.trials = self.folder / TRIALS

    def open(self) -> None:
        """Creates the folder (with its marker) if needed; drops half-written files."""
        self.trials.mkdir(parents=True, exist_ok=True)
        marker = self.folder / MARKER_NAME
        if not marker.exists():
            marker.write_text("written by drake-walk sweep: an incremental store of "
                              "trials (see drake_walk/studies/sweep/store.py)\n")
        for stale in self.trials.glob(".*.tmp"):
            stale.unlink(missing_ok=True)

    def finished(self) -> dict:
        """trial id -> row (dict) of every trial already in the store."""
        rows = {}
        if not self.trials.is_dir():
            return rows
        for path in self.trials.glob("*.parquet"):
            try:
                frame = pd.read_parquet(path)
            except Exception:  # unreadable (a foreign file): run that trial again
                continue
            if len(frame) == 1:
                rows[path.stem] = frame.iloc[0].to_dict()
        return rows

    def write(self, trial_id: str, row: dict) -> None:
        """One finished trial, atomically."""
        path = self.trials / f"{trial_id}.parquet"
        temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        pd.DataFrame([row]).to_parquet(temporary, index=False)
        os.replace(temporary, path)

    def write_frame(self, name: str, frame: pd.DataFrame) -> None:
        path = self.folder / name
        temporary = path.with_name(f".{path.name}.{os.getpid()}.tmp")
        frame.to_parquet(temporary, index=False)
        os.replace(temporary, path)

    def write_manifest(self, manifest: dict) -> None:
        atomic_write_text(self.folder / MANIFEST, json.dumps(manifest, indent=2) + "\n")
