"""The guide stays true to the code: the generated reference is current, links resolve,
the front page stays short, and no page tells history by issue number."""

import importlib.util
import re
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parent.parent
PAGES = [REPO / "README.md", REPO / "CHANGELOG.md", *sorted((REPO / "docs").rglob("*.md"))]
LINK = re.compile(r"\]\(([^)#\s]+)(#[^)]*)?\)")


def _reference_script():
    spec = importlib.util.spec_from_file_location(
        "scenario_reference", REPO / "scripts" / "scenario_reference.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def test_the_scenario_reference_is_what_the_dataclasses_say():
    script = _reference_script()
    assert script.PAGE.read_text() == script.render(), (
        "docs/scenario-reference.md is stale: run python scripts/scenario_reference.py")


def test_the_reference_states_every_field_of_the_scenario():
    text = (REPO / "docs" / "scenario-reference.md").read_text()
    for name in ("gait.step_period", "controller.k_p", "walk.push.force",
                 "robot.sole_sink_compensation", "ground.tilt_degrees", "plant.time_step",
                 "simulator.integration_scheme", "dance.hand_task.period"):
        assert f"| `{name}` |" in text, name
    # The validation's own words give the ranges.
    assert "must be in (0, step_period/2)" in text


def test_the_front_page_is_short():
    lines = (REPO / "README.md").read_text().splitlines()
    assert len(lines) <= 150, f"README.md has {len(lines)} lines"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(REPO)))
def test_every_relative_link_resolves(page):
    broken = []
    for match in LINK.finditer(page.read_text()):
        target = match.group(1)
        if "://" in target or target.startswith("mailto:"):
            continue
        if not (page.parent / target).exists():
            broken.append(target)
    assert not broken, f"{page.name}: broken links {broken}"


@pytest.mark.parametrize("page", PAGES, ids=lambda p: str(p.relative_to(REPO)))
def test_no_page_cites_an_issue_number(page):
    if page.name == "CHANGELOG.md":
        return  # the history may name what it was
    cited = re.findall(r"\bissues? ?#?\d+", page.read_text(), flags=re.IGNORECASE)
    assert not cited, f"{page.name} cites {cited}: name the topic instead"


def test_the_code_cites_no_issue_number():
    cited = [f"{path.relative_to(REPO)}: {m}" for path in (REPO / "drake_walk").rglob("*")
             if path.suffix in (".py", ".yaml", ".md")
             for m in re.findall(r"\bissues? ?#?\d+", path.read_text(), flags=re.IGNORECASE)]
    assert not cited, cited
