"""`drake-walk diagrams`: a Graphviz .dot and a rendered .svg of each project diagram."""

import shutil
import xml.etree.ElementTree as ElementTree

import pytest

from drake_walk.runs import diagrams as graph_export
from drake_walk.runs.diagrams import project_diagrams
from drake_walk.cli import main
from drake_walk.config.scenario import Scenario

HAVE_DOT = shutil.which("dot") is not None


@pytest.fixture(scope="module")
def diagrams():
    return project_diagrams(Scenario())


def _subsystem_names(diagram):
    return [system.get_name() for system in diagram.GetSystems()]


def test_gait_planning_graph_names_its_systems(diagrams):
    dot = diagrams["gait_planning"].GetGraphvizString(max_depth=1)
    for name in ("zmp_planner", "com_planner", "swing_foot_planner",
                 "zmp_desired_logger", "com_desired_logger", "support_phase_logger"):
        assert name in dot, name
    # The planners are wired to their loggers by named ports.
    for port in ("zmp_desired", "support_phase", "com_desired"):
        assert port in dot


def test_every_graph_names_every_subsystem(diagrams):
    for name, diagram in diagrams.items():
        dot = diagram.GetGraphvizString(max_depth=1)
        assert dot.lstrip().startswith("digraph"), name
        for subsystem in _subsystem_names(diagram):
            assert subsystem in dot, f"{name}: {subsystem}"


def test_the_dance_diagram_is_exported(diagrams):
    # `drake-walk diagrams --help`: "graphs of every diagram the project builds"; the
    # dance (drake_walk.dancing.build_dance_diagram) is one of them.
    assert "dance" in diagrams, f"exported: {sorted(diagrams)}"


def test_diagrams_command_writes_dot_and_svg(tmp_path, capfd):
    out = tmp_path / "graphs"
    code = main(["diagrams", "--out", str(out)])
    err = capfd.readouterr().err
    if not HAVE_DOT:
        # Without Graphviz the command refuses, in one line, and writes nothing.
        assert code == 2 and err.count("\n") == 1 and "dot" in err
        assert not out.exists()
        pytest.skip("Graphviz 'dot' is not installed: the .svg files cannot be rendered")
    assert code == 0, err
    names = sorted(project_diagrams(Scenario()))
    assert names
    written = sorted(p.name for p in out.iterdir() if not p.name.startswith("."))
    assert written == sorted([f"{n}.dot" for n in names] + [f"{n}.svg" for n in names])
    dot = (out / "gait_planning.dot").read_text()
    for system in ("zmp_planner", "com_planner", "swing_foot_planner"):
        assert system in dot
    for name in names:
        root = ElementTree.parse(out / f"{name}.svg").getroot()
        assert root.tag.endswith("svg"), name
    # The rendering carries the systems' names as text.
    assert "zmp_planner" in (out / "gait_planning.svg").read_text()


def test_diagrams_without_graphviz_is_one_line_and_writes_nothing(tmp_path, capfd,
                                                                  monkeypatch):
    monkeypatch.setattr(graph_export.shutil, "which", lambda name: None)
    out = tmp_path / "graphs"
    code = main(["diagrams", "--out", str(out)])
    captured = capfd.readouterr()
    assert code == 2
    assert captured.err.count("\n") == 1 and "'dot'" in captured.err
    assert "Traceback" not in captured.err
    assert not out.exists()
