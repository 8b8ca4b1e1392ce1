"""What the hostile-input tests share: running the CLI in this process, judging its one
stderr line, writing an input file, the hostile values a field is given, and the
hypothesis budget (small in CI; larger with DRAKE_WALK_HOSTILE_EXAMPLES=N)."""

import os
from pathlib import Path

from hypothesis import HealthCheck, settings

from drake_walk import cli

REPO = Path(__file__).resolve().parent.parent
# Derandomized (the same examples on every CI run) and without an example database (no
# .hypothesis folder in the repository).
FAST = settings(max_examples=40, deadline=None, derandomize=True, database=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])
# Hostile values for a scalar field, as YAML text.
HOSTILE = [".nan", ".inf", "-.inf", "-1.0", "0", "1e300", "-1e300", "1.0e-300",
           "99999999999999999999", "''", "fast", "true", "null", "[]", "{}", "[1, 2, 3]",
           "[.nan, 1.0]", "1e6"]


def examples(default: int) -> int:
    """The number of hypothesis examples of a property test: `default` in CI, or
    DRAKE_WALK_HOSTILE_EXAMPLES for a longer search."""
    return int(os.environ.get("DRAKE_WALK_HOSTILE_EXAMPLES", default))


def run_main(argv, capfd):
    """(exit status, stdout, stderr) of the CLI's main, in this process."""
    try:
        code = cli.main([str(a) for a in argv])
    except SystemExit as e:
        code = e.code
    out, err = capfd.readouterr()
    return code, out, err


def one_line_error(code, err, *says, status=2):
    assert code == status, err
    assert "Traceback" not in err
    assert err.count("\n") == 1 and err.endswith("\n"), repr(err)
    for text in says:
        assert text in err, f"{text!r} not in {err!r}"


def write(tmp_path, text, name="s.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return path


def subprocess_env():
    return {**os.environ, "PYTHONPATH": str(REPO), "MPLBACKEND": "Agg"}
