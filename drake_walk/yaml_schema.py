"""Loading a YAML file into a dataclass schema, with errors that name the field.

Every key and every value's kind is checked against the schema before
`pydrake.common.yaml.yaml_load_typed` reads the text, so a misspelled field or a number
given as text is reported by its dotted path (`gait.step_period`, `legs[0].sole.body`).
Scenarios and robot descriptions both load through here.
"""

import dataclasses
import typing
from pathlib import Path

from pydrake.common.yaml import yaml_load, yaml_load_typed

from drake_walk.errors import InputError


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
            f"{where or what}: expected a mapping of fields, got {data!r}")
    for key, value in data.items():
        name = f"{where}.{key}" if where else key
        if key not in fields:
            raise InputError(
                f"unknown {what} field '{name}': valid fields here are "
                f"{', '.join(sorted(fields))}")
        check_value(value, fields[key].type, name, what)


_SCALAR_KINDS = {float: "a number", int: "a whole number", bool: "true or false",
                 str: "a string"}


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
            float: isinstance(value, (int, float)) and not isinstance(value, bool),
            int: isinstance(value, int) and not isinstance(value, bool),
            bool: isinstance(value, bool),
            str: isinstance(value, str),
        }[field_type]
        if not fits:
            raise InputError(f"{name} = {value!r}: must be {_SCALAR_KINDS[field_type]}")
    elif origin is list:
        if not isinstance(value, list):
            raise InputError(f"{name} = {value!r}: must be a list")
        (item_type,) = field_type.__args__
        for i, item in enumerate(value):
            check_value(item, item_type, f"{name}[{i}]", what)
    elif origin is dict:
        if not isinstance(value, dict):
            raise InputError(f"{name} = {value!r}: must be a mapping")
        _, item_type = field_type.__args__
        for key, item in value.items():
            check_value(item, item_type, f"{name}.{key}", what)
    elif isinstance(field_type, type):
        check_keys(value, field_type, name, what)


def _read_checked(path: str | Path, schema, what: str) -> tuple[str, dict]:
    path = Path(path)
    if not path.is_file():
        raise InputError(f"{what} file '{path}' does not exist or is not a file")
    text = path.read_text()
    try:
        raw = yaml_load(data=text) if text.strip() else {}
    except Exception as e:
        raise InputError(f"{what} file '{path}' is not valid YAML: "
                         f"{str(e).splitlines()[0]}") from None
    raw = raw if raw is not None else {}
    check_keys(raw, schema, "", what)
    return text, raw


def read_yaml_mapping(path: str | Path, schema, what: str) -> dict:
    """The YAML file at `path` as plain data, every key and kind checked against the
    dataclass `schema` (InputError as load_yaml_file)."""
    return _read_checked(path, schema, what)[1]


def load_yaml_file(path: str | Path, schema, what: str, defaults=None):
    """The dataclass `schema` loaded from the YAML file at `path` over `defaults` (an
    instance of `schema`; its own defaults if None).

    InputError (naming the file and the field) for a missing file, invalid YAML, an
    unknown field or a value of the wrong kind."""
    text, _ = _read_checked(path, schema, what)
    try:
        return yaml_load_typed(schema=schema, data=text or "{}", defaults=defaults)
    except Exception as e:
        raise InputError(f"{what} file '{path}': {type(e).__name__}: "
                         f"{str(e).splitlines()[0] if str(e) else 'bad value'}"
                         ) from None
