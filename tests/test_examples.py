"""The tutorials in examples/ run, on the public API alone."""

import ast
import importlib.util
import math
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def _load(name: str):
    spec = importlib.util.spec_from_file_location(f"example_{name}", EXAMPLES / f"{name}.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.py")), ids=lambda p: p.name)
def test_an_example_uses_the_public_api_only(path):
    tree = ast.parse(path.read_text())
    deep = [node.module for node in ast.walk(tree)
            if isinstance(node, ast.ImportFrom) and node.module
            and node.module.startswith("drake_walk")]
    deep += [a.name for node in ast.walk(tree) if isinstance(node, ast.Import)
             for a in node.names if a.name.startswith("drake_walk.")]
    assert not deep, f"{path.name} reaches below the public API: {deep}"
    assert ast.get_docstring(tree), f"{path.name} has no docstring"


def test_every_example_is_listed_and_smoke_tested():
    listed = (EXAMPLES / "README.md").read_text()
    tested = Path(__file__).read_text()
    for path in EXAMPLES.glob("*.py"):
        assert f"({path.name})" in listed, f"examples/README.md does not list {path.name}"
        assert f'_load("{path.stem}")' in tested, f"{path.name} has no smoke test here"


def test_the_plan_example_realises_its_zmp(tmp_path):
    residual = _load("plan_gait").main(str(tmp_path / "plan.png"), steps=2)
    assert residual < 1e-9
    assert (tmp_path / "plan.png").stat().st_size > 0


def test_the_walk_example_walks(tmp_path):
    metrics = _load("walk").main("humanoid", str(tmp_path / "walk"), steps=2)
    assert metrics["steps_completed"] == 2 and not metrics["fell"]
    assert (tmp_path / "walk" / "metrics.json").is_file()


def test_the_dance_example_shows_what_the_compensation_buys(tmp_path):
    figures = _load("dance").main("humanoid", str(tmp_path / "dance"), duration=3.0)
    assert figures[True] < figures[False]


def test_the_steered_example_follows_its_commands(tmp_path):
    metrics = _load("steered_walk").main("humanoid", str(tmp_path / "steered"),
                                         seconds_each=1.0)
    assert metrics["steps_completed"] >= 2 and not metrics["fell"]


def test_the_own_loop_example_reads_its_loggers():
    rms = _load("own_loop").main("humanoid", steps=1)
    assert math.isfinite(rms) and rms < 0.02
