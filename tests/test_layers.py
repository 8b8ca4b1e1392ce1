"""The package's layers: imports flow one way, from the command line down to the math.

Each sub-package has a rank; a module may import from its own rank or below, never from
above (function-level imports included: a lazy import is still a dependency). The
public API (drake_walk/__init__.py) stands above everything, as a facade.
"""

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parent.parent / "drake_walk"

# Lowest first. A sub-package missing here fails the test: place it when adding it.
LAYERS = [
    ("common",),                                  # errors, paths, checked YAML reading
    ("gait", "kinematics", "control", "dance"),   # the paper's math, no simulator
    ("robots",),                                  # robot descriptions and models
    ("config",),                                  # the run's YAML dataclasses
    ("systems", "plant"),                         # Fig. 4's blocks and the robot
    ("analysis",),                                # metrics, plots, reports from logs
    ("planning",),                                # a scenario's gait plan
    ("builders",),                                # the diagrams
    ("runs",),                                    # one function per command
    ("studies",),                                 # bench, campaigns, the ISS study
    ("cli",),                                     # argparse and exit statuses
]
RANK = {name: rank for rank, names in enumerate(LAYERS) for name in names}
FACADE = len(LAYERS)


def _layer(module: str) -> int:
    """The rank of a dotted module name inside drake_walk."""
    parts = module.split(".")
    if parts == ["drake_walk"]:
        return FACADE
    if parts[1] not in RANK:
        raise AssertionError(f"{module}: drake_walk.{parts[1]} has no layer in LAYERS")
    return RANK[parts[1]]


def _imports(path: Path) -> list[tuple[int, str]]:
    tree = ast.parse(path.read_text())
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.module and (
                node.module == "drake_walk" or node.module.startswith("drake_walk.")):
            if node.module == "drake_walk":  # from drake_walk import x: x is a sub-package
                found += [(node.lineno, f"drake_walk.{a.name}") for a in node.names]
            else:
                found.append((node.lineno, node.module))
        elif isinstance(node, ast.Import):
            found += [(node.lineno, a.name) for a in node.names
                      if a.name.startswith("drake_walk.")]
    return found


MODULES = sorted(p for p in PACKAGE.rglob("*.py"))


def _module_name(path: Path) -> str:
    parts = path.relative_to(PACKAGE.parent).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@pytest.mark.parametrize("path", MODULES, ids=lambda p: str(p.relative_to(PACKAGE)))
def test_a_module_imports_nothing_from_a_layer_above_its_own(path):
    module = _module_name(path)
    own = _layer(module)
    upward = [f"line {line}: {target} (layer {LAYERS[_layer(target)]})"
              for line, target in _imports(path)
              if _layer(target) > own and _layer(target) != FACADE]
    facade = [f"line {line}: {target}" for line, target in _imports(path)
              if target == "drake_walk" and module != "drake_walk"]
    assert not upward, f"{module} (layer {LAYERS[own] if own < FACADE else 'facade'}) " \
                       f"imports from above: {upward}"
    assert not facade, f"{module} imports the public facade: {facade}"


def test_the_rule_catches_an_upward_import(tmp_path):
    # The check itself must be able to fail: a math module importing a diagram builder.
    bad = tmp_path / "bad.py"
    bad.write_text("from drake_walk.builders.walk import build_walk_diagram\n")
    (target,) = [t for _, t in _imports(bad)]
    assert _layer(target) > RANK["gait"]


def test_every_sub_package_has_a_layer():
    for child in PACKAGE.iterdir():
        if child.is_dir() and (child / "__init__.py").exists():
            assert child.name in RANK, f"drake_walk/{child.name}/ has no layer"
    loose = sorted(p.name for p in PACKAGE.glob("*.py") if p.name != "__init__.py")
    assert len(loose) <= 3, f"modules directly in drake_walk/: {loose}"
