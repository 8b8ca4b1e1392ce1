"""Every example in scripts/ runs: `python scripts/X.py --out DIR --quick` exits 0 and
writes its output into DIR (the convention each script follows)."""

import os
import subprocess
import sys
from pathlib import Path

import pytest

SCRIPTS_DIR = Path(__file__).resolve().parent.parent / "scripts"
SCRIPTS = sorted(SCRIPTS_DIR.glob("*.py"))


def test_there_are_scripts():
    assert {"plan_gait.py", "dance.py"} <= {path.name for path in SCRIPTS}


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda path: path.name)
def test_script_runs_quick(script, tmp_path):
    out = tmp_path / "out"
    result = subprocess.run([sys.executable, str(script), "--out", str(out), "--quick"],
                            cwd=tmp_path, capture_output=True, text=True, timeout=600,
                            env={**os.environ, "MPLBACKEND": "Agg"})
    assert result.returncode == 0, result.stderr
    assert "Traceback" not in result.stderr
    written = [path for path in out.rglob("*") if path.is_file()]
    assert written, f"{script.name} wrote nothing into --out"
    assert all(path.stat().st_size > 0 for path in written)
    # Nothing outside --out: the script writes where it is told.
    assert sorted(p.name for p in tmp_path.iterdir()) == ["out"]


@pytest.mark.parametrize("script", SCRIPTS, ids=lambda path: path.name)
def test_script_has_help(script):
    result = subprocess.run([sys.executable, str(script), "--help"], capture_output=True,
                            text=True, timeout=120)
    assert result.returncode == 0, result.stderr
    assert "--out" in result.stdout and "--quick" in result.stdout
