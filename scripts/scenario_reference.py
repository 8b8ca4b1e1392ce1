"""Writes docs/scenario-reference.md: every scenario field, its unit, default and range.

    python scripts/scenario_reference.py            # rewrite docs/scenario-reference.md
    python scripts/scenario_reference.py --check    # exit 1 if the page is stale
    python scripts/scenario_reference.py --out DIR [--quick]  # write it into DIR
                                                    # (--quick: without the ranges)

Everything on the page comes from the code, so it cannot drift from it:
- the fields, their types and the default scenario's values from the dataclasses
  (`dataclasses.fields`, `default_scenario()` of the default robot);
- each field's description and unit from its comment in the dataclass's source (the
  first `[...]` of the comment is the unit);
- each field's valid range from the scenario's own validation: the field is set to
  probe values (NaN, very large and very small numbers, an unknown word, an empty
  list) and the refusal's message, "must be ...", is what the page states.
tests/test_docs.py fails when the page differs from what this script writes.
"""

import argparse
import copy
import dataclasses
import inspect
import re
import sys
import typing
from pathlib import Path

from drake_walk.common.errors import InputError
from drake_walk.config.scenario import Scenario, default_scenario
from drake_walk.robots import DEFAULT_ROBOT

PAGE = Path(__file__).resolve().parent.parent / "docs" / "scenario-reference.md"
PROBING = True  # False (--quick): the page without the valid ranges, in a second
FLOAT_PROBES = (float("nan"), -1e12, -1.0, 0.0, 1e12)
INT_PROBES = (-1, 10**9)
WORD_PROBE = "no-such-value"
UNIT = re.compile(r"\[([^\]]+)\]")
# The "field = value: " prefixes of a refusal, before what it says of the range.
ECHOED_VALUES = re.compile(r"^(?:[^:]*?= [^:]*?: )+")
# A refusal that quotes a probe value, or a figure computed from one.
PROBE_ECHO = re.compile(r"nan|\de[+-]\d|1000000000|-1\.0\b")


def field_comments(cls) -> dict[str, str]:
    """Each field's comment: the comment lines just above it and the one beside it."""
    try:
        lines = inspect.getsource(cls).splitlines()
    except (OSError, TypeError):
        return {}
    comments, above = {}, []
    for line in lines:
        stripped = line.strip()
        if stripped.startswith("#"):
            above.append(stripped.lstrip("#").strip())
            continue
        match = re.match(r"(\w+)\s*:[^=]*(=.*)?$", stripped)
        if match and not stripped.startswith(("def ", "class ", "return")):
            beside = stripped.split("#", 1)[1].strip() if "#" in stripped else ""
            comments[match.group(1)] = " ".join(above + ([beside] if beside else []))
        above = []
    return comments


def is_dataclass_type(kind) -> bool:
    return isinstance(kind, type) and dataclasses.is_dataclass(kind)


def unwrap_optional(kind):
    if typing.get_origin(kind) is typing.Union:
        args = [a for a in typing.get_args(kind) if a is not type(None)]
        if len(args) == 1:
            return args[0], True
    return kind, False


def type_name(kind) -> str:
    inner, optional = unwrap_optional(kind)
    origin = typing.get_origin(inner)
    if origin is list:
        (item,) = typing.get_args(inner)
        text = f"list of {type_name(item)}"
    else:
        text = getattr(inner, "__name__", str(inner))
    return f"{text} or null" if optional else text


def show(value) -> str:
    if dataclasses.is_dataclass(value):
        return "(see below)"
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, list):
        return "[" + ", ".join(show(v) for v in value) + "]" if len(value) < 8 else \
            f"{len(value)} items"
    if value is None:
        return "null"
    if isinstance(value, str):
        return f"'{value}'" if value else "''"
    return str(value)


def _get(root, path):
    for part in path:
        root = root[part] if isinstance(part, int) else getattr(root, part)
    return root


def _set(root, path, value):
    parent = _get(root, path[:-1])
    if isinstance(path[-1], int):
        parent[path[-1]] = value
    else:
        setattr(parent, path[-1], value)


def refusals(scenario: Scenario, path: tuple, name: str, kind, current) -> list[str]:
    """The validation's words for probe values of the field at `path`."""
    if not PROBING:
        return []
    inner, _ = unwrap_optional(kind)
    if inner is float:
        probes = FLOAT_PROBES
    elif inner is int:
        probes = INT_PROBES
    elif inner is str:
        probes = (WORD_PROBE,)
    elif typing.get_origin(inner) is list and typing.get_args(inner)[0] in (float, int):
        width = len(current) if isinstance(current, list) and current else 1
        probes = ([float("nan")] * width, [], [0.0] * (width + 1),
                  [-1e12] * width, [1e12] * width)
    else:
        return []
    found = []
    for probe in probes:
        trial = copy.deepcopy(scenario)
        _set(trial, path, copy.deepcopy(probe))
        try:
            trial.validate()
        except InputError as e:
            message = " ".join(str(e).split())
            if name.replace("[i]", "[0]") not in message:
                continue  # another field's refusal, made by the probe
            words = ECHOED_VALUES.sub("", message)
            if PROBE_ECHO.search(words):
                continue  # the words quote the probe (or figures made from it)
            if words not in found:
                found.append(words)
        except Exception:  # noqa: BLE001 - a probe the validation does not expect
            continue
    return found


def rows(scenario: Scenario, cls, path: tuple, prefix: str) -> list[list[str]]:
    """Table rows for the fields of `cls` at `path` in the scenario (recursing into
    nested dataclasses and into one item of lists of dataclasses)."""
    comments = field_comments(cls)
    hints = typing.get_type_hints(cls)
    result = []
    for field in dataclasses.fields(cls):
        name = f"{prefix}{field.name}"
        kind = hints.get(field.name, field.type)
        value = _get(scenario, path + (field.name,))
        inner, _ = unwrap_optional(kind)
        comment = comments.get(field.name, "")
        unit = UNIT.search(comment)
        if is_dataclass_type(inner):
            meaning = comment or f"a {inner.__name__}, fields below"
            if value is None:
                meaning += " (unset: the defaults below do not apply)"
            result.append([name, type_name(kind), show(value), "", meaning,
                           "a mapping of the fields below" +
                           (", or null" if value is None else "")])
            nested = copy.deepcopy(scenario)
            if value is None:
                _set(nested, path + (field.name,), inner())
            result += rows(nested, inner, path + (field.name,), f"{name}.")
            continue
        if typing.get_origin(inner) is list and is_dataclass_type(typing.get_args(inner)[0]):
            item = typing.get_args(inner)[0]
            result.append([name, type_name(kind), show(value), "", comment,
                           f"a list of {item.__name__} mappings (fields below)"])
            nested = copy.deepcopy(scenario)
            _set(nested, path + (field.name,), [item()])
            result += rows(nested, item, path + (field.name, 0), f"{name}[i].")
            continue
        if hasattr(inner, "__fields__") and not dataclasses.is_dataclass(inner):
            result.append([name, inner.__name__, "(see below)", "", comment,
                           f"Drake's {inner.__name__}, fields below"])
            for drake_field in inner.__fields__:
                sub = f"{name}.{drake_field.name}"
                sub_value = getattr(value, drake_field.name)
                result.append([sub, type_name(drake_field.type), show(sub_value), "",
                               f"Drake's {inner.__name__}.{drake_field.name}",
                               "; ".join(refusals(scenario, path + (field.name,
                                                                    drake_field.name),
                                                  sub, drake_field.type, sub_value))
                               or "as Drake accepts it (checked by Drake)"])
            continue
        words = refusals(scenario, path + (field.name,), name, kind, value)
        if inner is bool:
            valid = "true or false"
        else:
            valid = "; ".join(words) if words else "any (no range checked at load)"
        result.append([name, type_name(kind), show(value), unit.group(1) if unit else "",
                       comment, valid])
    return result


def cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def render() -> str:
    scenario = default_scenario(DEFAULT_ROBOT)
    lines = [
        "# Scenario reference",
        "",
        "<!-- Generated by scripts/scenario_reference.py from the dataclasses; do not "
        "edit by hand: tests/test_docs.py fails when it is stale. -->",
        "",
        "A scenario file is YAML over these defaults: write only the fields you change "
        "(see [Scenarios](scenarios.md)). Defaults are those of the default robot, "
        f"`{DEFAULT_ROBOT}`; the gait and the servo gains default to each robot's own "
        "(`drake-walk robots`). The valid range is the scenario's own check, in its "
        "words: a value outside it is refused before any work, with exit status 2.",
        "",
        "| field | type | default | unit | meaning | valid |",
        "| --- | --- | --- | --- | --- | --- |",
    ]
    for row in rows(scenario, Scenario, (), ""):
        lines.append("| " + " | ".join(cell(c) for c in [f"`{row[0]}`", *row[1:]]) + " |")
    return "\n".join(lines) + "\n"


def main(argv=None) -> int:
    global PROBING
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="exit 1 if the page is not what this script writes")
    parser.add_argument("--out", help="write the page into this folder instead of docs/")
    parser.add_argument("--quick", action="store_true",
                        help="leave out the valid ranges (the slow part: every field is "
                             "probed through the scenario's validation)")
    args = parser.parse_args(argv)
    PROBING = not args.quick
    text = render()
    if args.check:
        stale = not PAGE.is_file() or PAGE.read_text() != text
        print(f"{PAGE}: {'stale' if stale else 'up to date'}")
        return 1 if stale else 0
    page = PAGE if args.out is None else Path(args.out) / PAGE.name
    page.parent.mkdir(parents=True, exist_ok=True)
    page.write_text(text)
    print(f"wrote {page}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
