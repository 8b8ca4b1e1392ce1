"""Loading a YAML file into a dataclass schema, with errors that name the field.

Every key and every value's kind is checked against the schema before
`pydrake.common.yaml.yaml_load_typed` reads the text, so a misspelled field or a number
given as text is reported by its dotted path (`gait.step_period`, `legs[0].sole.body`).
Scenarios and robot descriptions both load through here.

Drake reads YAML 1.1, where a float needs a dot (`1.0e-3`) and `1e-3` is text, but its
typed loader converts such text to the float field it fills; the check here accepts in
a float field what YAML 1.2 calls a float (`1e-3`, `1e6`, `.5`), and refuses other text.
A key given twice is refused (YAML keeps the last silently); bytes that are not UTF-8,
and files larger than MAX_FILE_BYTES, are refused in one line; a file of comments only
is an empty file (all defaults). Aliases are counted as what they expand to, before any
loader expands them: a file whose nodes, aliases expanded, pass MAX_EXPANDED_NODES (a
"billion laughs" of nested aliases, a few hundred bytes that expand to 10^9 nodes) is
refused, where Drake's loader would run until killed.
"""

import dataclasses
import re
import typing
from pathlib import Path

from pydrake.common.yaml import yaml_load, yaml_load_typed

from drake_walk.common.errors import InputError


def check_keys(data, schema, where: str, what: str = "scenario") -> None:
    """Names any key of `data` unknown to the dataclass `schema`, with the valid ones."""
    if dataclasses.is_dataclass(schema):
        fields = {f.name: f for f in dataclasses.fields(schema)}
    elif hasattr(schema, "__fields__"):  # a pydrake config struct
        fields = {f.name: f for f in schema.__fields__}
    else:
        return
    if not isinstance(data, dict):
        raise InputError(
            f"{where or what}: expected a mapping of fields, got {show(data)}")
    for key, value in data.items():
        name = f"{where}.{key}" if where else str(key)
        if key not in fields:
            raise InputError(
                f"unknown {what} field '{show(name, 80)[1:-1]}': valid fields here are "
                f"{', '.join(sorted(fields))}")
        check_value(value, fields[key].type, name, what)


_SCALAR_KINDS = {float: "a number", int: "a whole number", bool: "true or false",
                 str: "a string"}
# A float in the YAML 1.2 core schema (what `1e-3` is; Drake's loader reads it too).
_YAML12_FLOAT = re.compile(r"[-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?")
MAX_FILE_BYTES = 1_000_000
# The largest file, in YAML nodes with its aliases expanded: a robot description has a
# few hundred, a campaign a few thousand; one of MAX_FILE_BYTES has at most ~5e5.
MAX_EXPANDED_NODES = 1_000_000


def show(value, limit: int = 60) -> str:
    """repr(value), cut to `limit` characters (a message stays one readable line)."""
    text = repr(value)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def is_number_text(value) -> bool:
    """Whether `value` is text that YAML 1.2 reads as a float (`1e-3`, `-2E+6`)."""
    return isinstance(value, str) and _YAML12_FLOAT.fullmatch(value.strip()) is not None


def check_value(value, field_type, name: str, what: str = "scenario") -> None:
    """Names a value whose kind does not fit its field (a number given as text, a
    mapping where a list belongs, ...), before yaml_load_typed sees it."""
    origin = getattr(field_type, "__origin__", None)
    if origin is typing.Union and type(None) in field_type.__args__:
        if value is None:
            return
        (field_type,) = [t for t in field_type.__args__ if t is not type(None)]
        origin = getattr(field_type, "__origin__", None)
    if field_type in _SCALAR_KINDS:
        fits = {
            float: (isinstance(value, (int, float)) and not isinstance(value, bool)
                    or is_number_text(value)),
            int: isinstance(value, int) and not isinstance(value, bool),
            bool: isinstance(value, bool),
            str: isinstance(value, str),
        }[field_type]
        if not fits:
            raise InputError(f"{name} = {show(value)}: must be "
                             f"{_SCALAR_KINDS[field_type]}")
    elif origin is list:
        if not isinstance(value, list):
            raise InputError(f"{name} = {show(value)}: must be a list")
        (item_type,) = field_type.__args__
        for i, item in enumerate(value):
            check_value(item, item_type, f"{name}[{i}]", what)
    elif origin is dict:
        if not isinstance(value, dict):
            raise InputError(f"{name} = {show(value)}: must be a mapping")
        _, item_type = field_type.__args__
        for key, item in value.items():
            check_value(item, item_type, f"{name}.{key}", what)
    elif isinstance(field_type, type):
        check_keys(value, field_type, name, what)


def expanded_size(text: str) -> int | None:
    """The number of nodes of the YAML `text` with every alias expanded (an anchored
    node counted once per use), computed on PyYAML's node graph without expanding it;
    None if PyYAML cannot compose the text (Drake's loader then judges it)."""
    try:
        import yaml
        nodes = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
    except Exception:
        return None
    sizes: dict[int, int] = {}  # id(node) -> its expanded size
    for root in nodes:
        # Post-order without recursion: a deep nesting must not hit Python's stack limit.
        stack = [(root, False)]
        while stack:
            node, children_done = stack.pop()
            if id(node) in sizes:
                continue
            if isinstance(node, yaml.SequenceNode):
                children = node.value
            elif isinstance(node, yaml.MappingNode):
                children = [item for pair in node.value for item in pair]
            else:
                sizes[id(node)] = 1
                continue
            if children_done:
                sizes[id(node)] = 1 + sum(sizes.get(id(child), 1) for child in children)
            else:
                stack.append((node, True))
                stack.extend((child, False) for child in children
                             if id(child) not in sizes)
    return sum(sizes[id(root)] for root in nodes)


def duplicate_key(text: str) -> str | None:
    """'gait.step_period (lines 2 and 5)' for the first key given twice in one mapping
    of the YAML `text`, or None. (PyYAML composes the node tree; a file it cannot
    read but Drake can is not judged here.)"""
    try:
        import yaml
        nodes = list(yaml.compose_all(text, Loader=yaml.SafeLoader))
    except Exception:
        return None

    def walk(node, where):
        if isinstance(node, yaml.MappingNode):
            seen = {}
            for key, value in node.value:
                label = key.value if isinstance(key, yaml.ScalarNode) else None
                name = f"{where}.{label}" if where else str(label)
                if label is not None and label != "<<":
                    if label in seen:
                        return (f"{name} (lines {seen[label] + 1} and "
                                f"{key.start_mark.line + 1})")
                    seen[label] = key.start_mark.line
                found = walk(value, name)
                if found:
                    return found
        elif isinstance(node, yaml.SequenceNode):
            for i, item in enumerate(node.value):
                found = walk(item, f"{where}[{i}]")
                if found:
                    return found
        return None

    for node in nodes:
        found = walk(node, "")
        if found:
            return found
    return None


def _non_text_key(text: str):
    """The first mapping key of `text` that YAML reads as other than text (1, true,
    null), or None."""
    try:
        import yaml
        data = yaml.safe_load(text)
    except Exception:
        return None
    stack = [data]
    while stack:
        item = stack.pop()
        if isinstance(item, dict):
            for key, value in item.items():
                if not isinstance(key, str):
                    return key
                stack.append(value)
        elif isinstance(item, list):
            stack.extend(item)
    return None


def read_text_file(path: Path, what: str) -> str:
    """The UTF-8 text of the file at `path`; InputError for a missing, oversized or
    non-UTF-8 file."""
    if not path.is_file():
        raise InputError(f"{what} file '{path}' does not exist or is not a file")
    try:
        size = path.stat().st_size
        if size > MAX_FILE_BYTES:
            raise InputError(f"{what} file '{path}' is {size} bytes; a {what} file is at "
                             f"most {MAX_FILE_BYTES} bytes")
        data = path.read_bytes()
    except OSError as e:
        raise InputError(f"{what} file '{path}': cannot read it: {e.strerror or e}"
                         ) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as e:
        line = data[:e.start].count(b"\n") + 1
        raise InputError(f"{what} file '{path}' is not UTF-8 text: byte "
                         f"0x{data[e.start]:02x} on line {line}") from None


def _read_checked(path: str | Path, schema, what: str) -> tuple[str, dict]:
    """The text of the YAML file at `path` and its plain data, every key and kind
    checked against the dataclass `schema`."""
    path = Path(path)
    text = read_text_file(path, what)
    if "\0" in text:
        raise InputError(f"{what} file '{path}' holds a NUL character: not YAML text")
    size = expanded_size(text)
    if size is not None and size > MAX_EXPANDED_NODES:
        raise InputError(f"{what} file '{path}': its aliases expand to {size:.3g} YAML "
                         f"nodes; a {what} file is at most {MAX_EXPANDED_NODES} (are "
                         f"anchors (&) and aliases (*) nested on purpose?)")
    try:
        raw = yaml_load(data=text) if text.strip() else None
    except Exception as e:
        key = _non_text_key(text)
        if key is not None:
            raise InputError(f"{what} file '{path}': the key {key!r} is not a field "
                             f"name (field names are text)") from None
        raise InputError(f"{what} file '{path}' is not valid YAML: "
                         f"{' '.join(str(e).split())[:200]}") from None
    if raw is None:  # empty, or comments only: all defaults
        raw, text = {}, "{}"
    if not isinstance(raw, dict):
        raise InputError(f"{what} file '{path}': must be a mapping of fields "
                         f"(name: value), got {show(raw)}")
    duplicate = duplicate_key(text)
    if duplicate:
        raise InputError(f"{what} file '{path}': the key {duplicate} is given twice")
    try:
        check_keys(raw, schema, "", what)
    except InputError as e:
        raise InputError(f"{what} file '{path}': {e}") from None
    return text, raw


def read_yaml_mapping(path: str | Path, schema, what: str) -> dict:
    """The YAML file at `path` as plain data, every key and kind checked against the
    dataclass `schema` (InputError as load_yaml_file)."""
    return _read_checked(path, schema, what)[1]


def load_yaml_file(path: str | Path, schema, what: str, defaults=None):
    """The dataclass `schema` loaded from the YAML file at `path` over `defaults` (an
    instance of `schema`; its own defaults if None).

    InputError (naming the file and the field) for a missing file, invalid YAML, an
    unknown field, a key given twice or a value of the wrong kind."""
    text, _ = _read_checked(path, schema, what)
    try:
        return yaml_load_typed(schema=schema, data=text, defaults=defaults)
    except Exception as e:
        raise InputError(f"{what} file '{path}': {type(e).__name__}: "
                         f"{' '.join(str(e).split())[:200] or 'bad value'}") from None
