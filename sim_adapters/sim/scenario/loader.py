"""Reading scenario files: YAML, ``extends``, validation, one-line error messages.

Every problem is an :class:`executive.adapter.ScenarioError` whose message is one line,
``<file>: <field path>: <problem>``, the path in YAML names with ``[i]`` indices (or
``line N`` for YAML syntax errors).
"""

from __future__ import annotations

import os
import re
import stat
import types
import typing
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel, ValidationError
from pydantic_core import ErrorDetails

from executive.adapter import ScenarioError
from sim_adapters.sim.scenario.checks import FieldProblem
from sim_adapters.sim.scenario.schema import Scenario
from sim_adapters.sim.scenario.steps import STEP_KINDS
from sim_adapters.sim.scenario.strict import short

SCENARIO_DIR = Path(__file__).resolve().parents[1] / "scenarios"
"""Where shipped scenarios live, inside the ``sim_adapters.sim`` package (package data, so a
wheel install has them too); a bare name ``x`` means ``SCENARIO_DIR / "x.yaml"``."""

MAX_FILE_BYTES = 1_000_000
"""A scenario file larger than this is refused unread (the shipped apartment is ~9 kB)."""
MAX_NESTING = 64
"""Deepest nesting of YAML lists and mappings accepted (a scenario needs under 10)."""
MAX_MESSAGE_CHARS = 1000
"""Longest error message [characters]; longer ones (a long name echoed back) are cut."""
ALIAS_BUDGET_NODES = 10_000
"""How many YAML nodes the aliases (``*name``) of one file may add in all when expanded;
more is refused before anything is built (a "billion laughs" file expands to 10^9)."""


# --------------------------------------------------------------------------- names


def available_scenarios(directory: Path = SCENARIO_DIR) -> list[str]:
    """Names of the scenarios in ``directory`` (file stems, sorted)."""
    return sorted(p.stem for p in directory.glob("*.yaml"))


def _is_bare_name(text: str) -> bool:
    return "/" not in text and "\\" not in text and not text.endswith((".yaml", ".yml"))


def resolve_scenario(name_or_path: str | Path) -> Path:
    """An existing path as is; else a bare name (no ``/``, no ``.yaml``, given as a string or
    a one-part Path) as a shipped scenario, ``SCENARIO_DIR / "<name>.yaml"``."""
    path = Path(name_or_path)
    if path.exists():
        return path
    text = str(name_or_path)
    if _is_bare_name(text):
        candidate = SCENARIO_DIR / f"{text}.yaml"
        if candidate.is_file():
            return candidate
        available = ", ".join(available_scenarios()) or "none"
        raise ScenarioError(f"{text}: unknown scenario (available in {SCENARIO_DIR}: {available})")
    raise ScenarioError(f"{text}: no such scenario file")


# --------------------------------------------------------------------------- YAML


class _StrictLoader(yaml.SafeLoader):
    """A safe loader that rejects repeated keys and reads only ``true``/``false`` as booleans
    (as YAML 1.2 does), so that keys like ``on`` and values like ``no`` stay strings."""


_BOOL_TAG = "tag:yaml.org,2002:bool"
_StrictLoader.yaml_implicit_resolvers = {
    first: [(tag, rx) for tag, rx in resolvers if tag != _BOOL_TAG]
    for first, resolvers in yaml.SafeLoader.yaml_implicit_resolvers.items()
}
_StrictLoader.add_implicit_resolver(
    _BOOL_TAG, re.compile(r"^(?:true|True|TRUE|false|False|FALSE)$"), list("tTfF")
)


def _construct_mapping(loader: _StrictLoader, node: yaml.MappingNode) -> dict[Any, Any]:
    loader.flatten_mapping(node)
    seen: set[Any] = set()
    for key_node, _ in node.value:
        key = loader.construct_object(key_node, deep=True)
        if not isinstance(key, str | int | float | bool | None):
            continue  # unhashable keys: construct_mapping reports them
        if key in seen:
            raise yaml.constructor.ConstructorError(
                None, None, f"duplicate key {key!r}", key_node.start_mark
            )
        seen.add(key)
    return loader.construct_mapping(node, deep=True)


_StrictLoader.add_constructor(yaml.resolver.BaseResolver.DEFAULT_MAPPING_TAG, _construct_mapping)


_NOT_A_FILE = (
    (stat.S_ISFIFO, "a named pipe (FIFO)"),
    (stat.S_ISCHR, "a character device"),
    (stat.S_ISBLK, "a block device"),
    (stat.S_ISSOCK, "a socket"),
)


def _read_text(path: Path) -> str:
    """The file's text; refuses what is not a regular file (a FIFO would block the read
    until someone writes to it, a device may never end) without reading from it."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | os.O_CLOEXEC)
        with os.fdopen(fd, "rb") as f:
            mode = os.fstat(f.fileno()).st_mode
            if not stat.S_ISREG(mode):
                what = next((n for test, n in _NOT_A_FILE if test(mode)), "not a regular file")
                raise ScenarioError(f"{path}: is {what}, not a scenario file")
            data = f.read(MAX_FILE_BYTES + 1)
        if len(data) > MAX_FILE_BYTES:
            raise ScenarioError(
                f"{path}: file too large (over {MAX_FILE_BYTES:,} bytes; a scenario needs a few kB)"
            )
        return data.decode("utf-8")
    except FileNotFoundError:
        raise ScenarioError(f"{path}: no such scenario file") from None
    except UnicodeDecodeError as exc:
        raise ScenarioError(f"{path}: not UTF-8 text ({exc.reason} at byte {exc.start})") from None
    except OSError as exc:
        raise ScenarioError(f"{path}: cannot read: {exc.strerror or exc}") from None


_EVENT_LOADER: Any = getattr(yaml, "CSafeLoader", None) or yaml.SafeLoader
"""libyaml's parser for the shape pass when installed: PyYAML's own scanner is quadratic in
the flow nesting depth (a line of 1000 ``[`` takes it seconds); events are the same."""


def _check_shape(text: str, source: str) -> None:
    """Refuse, from the event stream alone (nothing built, no recursion), a file too large,
    nested deeper than :data:`MAX_NESTING` or whose aliases expand past
    :data:`ALIAS_BUDGET_NODES`."""
    if len(text) > MAX_FILE_BYTES:
        raise ScenarioError(f"{source}: file too large (over {MAX_FILE_BYTES:,} characters)")
    try:
        _check_events(yaml.parse(text, Loader=_EVENT_LOADER), source)
    except yaml.MarkedYAMLError as exc:
        if "nesting depth" not in str(exc.problem):  # PyYAML words syntax errors as documented
            _check_events(yaml.parse(text, Loader=_StrictLoader), source)
            return
        mark = exc.problem_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "YAML"
        raise ScenarioError(f"{source}: {where}: nested deeper than {MAX_NESTING} levels") from None


def _check_events(events: Iterator[yaml.Event], source: str) -> None:
    sizes: dict[str, int] = {}  # anchor -> nodes in its expansion
    stack: list[list[Any]] = []  # open collections: [anchor, nodes so far]
    added = 0
    for event in events:
        if isinstance(event, yaml.CollectionStartEvent):
            if len(stack) >= MAX_NESTING:
                mark = event.start_mark
                raise ScenarioError(
                    f"{source}: line {mark.line + 1}, column {mark.column + 1}: nested deeper "
                    f"than {MAX_NESTING} levels"
                )
            stack.append([event.anchor, 1])
            continue
        if isinstance(event, yaml.CollectionEndEvent):
            anchor, size = stack.pop()
        elif isinstance(event, yaml.AliasEvent):
            mark = event.start_mark
            where = f"{source}: line {mark.line + 1}, column {mark.column + 1}"
            if any(open_anchor == event.anchor for open_anchor, _ in stack):
                raise ScenarioError(f"{where}: alias *{event.anchor} refers to itself")
            anchor, size = None, sizes.get(event.anchor, 1)
            added += size
            if added > ALIAS_BUDGET_NODES:
                raise ScenarioError(
                    f"{where}: aliases expand to more than {ALIAS_BUDGET_NODES:,} nodes "
                    "(an alias bomb?)"
                )
        elif isinstance(event, yaml.ScalarEvent):
            anchor, size = event.anchor, 1
        else:
            continue
        if anchor is not None:
            sizes[anchor] = size
        if stack:
            stack[-1][1] += size


def _parse_yaml(text: str, source: str) -> dict[str, Any]:
    try:
        _check_shape(text, source)
        data = yaml.load(text, Loader=_StrictLoader)  # a SafeLoader subclass
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        where = f"line {mark.line + 1}, column {mark.column + 1}" if mark else "YAML"
        problem = str(exc.problem or exc.context)
        if exc.context and exc.problem:
            started = f" at line {exc.context_mark.line + 1}" if exc.context_mark else ""
            problem += f" ({exc.context}{started})"
        raise ScenarioError(
            f"{source}: {where}: invalid YAML: {' '.join(problem.split())}"
        ) from None
    except yaml.YAMLError as exc:
        raise ScenarioError(f"{source}: YAML: invalid YAML: {' '.join(str(exc).split())}") from None
    if data is None:
        raise ScenarioError(f"{source}: (top level): the file is empty")
    if not isinstance(data, dict):
        raise ScenarioError(
            f"{source}: (top level): must be a mapping of fields, got {_yaml_type(data)}"
        )
    return data


# --------------------------------------------------------------------------- extends


def deep_merge(base: dict[str, Any], override: dict[str, Any]) -> dict[str, Any]:
    """``override`` onto ``base``: mappings merge key by key, anything else (lists too) is
    replaced; neither input is modified."""
    out = dict(base)
    for key, value in override.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = deep_merge(out[key], value)
        else:
            out[key] = value
    return out


def _extended(data: dict[str, Any], source: str, chain: tuple[Path, ...]) -> dict[str, Any]:
    """``data`` with its ``extends`` parent merged underneath (recursively)."""
    if "extends" not in data:
        return data
    parent_name = data["extends"]
    if not isinstance(parent_name, str) or not parent_name:
        raise ScenarioError(
            f"{source}: extends: must be a scenario name or path, got {_short(parent_name)}"
        )
    here = Path(source).parent if chain else Path.cwd()
    if _is_bare_name(parent_name):
        beside = here / f"{parent_name}.yaml"
        parent = beside if beside.is_file() else None
    else:
        parent = here / parent_name
    try:
        parent = parent if parent is not None else resolve_scenario(parent_name)
    except ScenarioError as exc:
        raise ScenarioError(f"{source}: extends: {exc}") from None
    if not parent.is_file():
        raise ScenarioError(f"{source}: extends: {parent}: no such scenario file")
    if parent.resolve() in chain:
        raise ScenarioError(
            f"{source}: extends: {parent_name!r} is {parent}, which is already being "
            "extended (a cycle)"
        )
    parent_source = str(parent)
    parent_data = _extended(
        _parse_yaml(_read_text(parent), parent_source),
        parent_source,
        (*chain, parent.resolve()),
    )
    _validate(parent_data, parent_source)  # report the parent's own errors against its file
    child = {k: v for k, v in data.items() if k != "extends"}
    return deep_merge(parent_data, child)


# --------------------------------------------------------------------------- validation


def _validate(data: dict[str, Any], source: str) -> Scenario:
    try:
        return Scenario.model_validate(data)
    except ValidationError as exc:
        errors = exc.errors(include_url=False)
        n = len(errors) - 1
        more = f" (and {n} more problem{'s' if n > 1 else ''})" if n else ""
        raise ScenarioError(_capped(f"{source}: {format_error(errors[0])}", more)) from None
    except FieldProblem as exc:
        raise ScenarioError(_capped(f"{source}: {exc.path}", f": {exc.problem}")) from None


def _capped(head: str, tail: str) -> str:
    """``head + tail`` on one line of at most :data:`MAX_MESSAGE_CHARS` (a name from the file
    may be long: the end is cut, not the file and field at the start)."""
    text = " ".join((head + tail).split())
    return text if len(text) <= MAX_MESSAGE_CHARS else text[: MAX_MESSAGE_CHARS - 3] + "..."


def parse_scenario(text: str, source: str) -> Scenario:
    """Parse and validate scenario YAML ``text``; ``source`` names it in errors (a path:
    a relative ``extends`` is looked up beside it)."""
    data = _parse_yaml(text, source)
    chain = (Path(source).resolve(),) if source else ()
    return _validate(_extended(data, source, chain), source)


def load_scenario(path: Path) -> Scenario:
    """Read, parse and validate a scenario file."""
    return parse_scenario(_read_text(Path(path)), str(path))


# --------------------------------------------------------------------------- messages


def _yaml_type(value: Any) -> str:
    if value is None:
        return "null"
    return {
        bool: "a boolean",
        int: "a number",
        float: "a number",
        str: "a string",
        list: "a list",
        tuple: "a list",
        dict: "a mapping",
    }.get(type(value), type(value).__name__)


_short = short


def _path(loc: tuple[int | str, ...]) -> str:
    out = ""
    for i, part in enumerate(loc):
        if isinstance(part, int):
            out += f"[{part}]"
        elif (
            i >= 2 and loc[i - 2] == "script" and isinstance(loc[i - 1], int) and part in STEP_KINDS
        ):
            continue  # pydantic's tag of the discriminated union, not a YAML key
        elif part == "[key]":
            continue  # pydantic's marker for a bad mapping key: the key is the part before
        else:
            out += f".{part}" if out else str(part)
    return out or "(top level)"


def _unwrap(annotation: Any) -> list[Any]:
    """The concrete classes an annotation may stand for (Annotated/Optional/unions opened)."""
    origin = typing.get_origin(annotation)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(annotation)[0])
    if origin in (typing.Union, types.UnionType):
        return [t for arg in typing.get_args(annotation) for t in _unwrap(arg)]
    return [annotation]


def _allowed_fields(loc: tuple[int | str, ...]) -> list[str] | None:
    """The YAML keys allowed in the mapping at ``loc`` (best effort, None if unknown)."""
    current: list[Any] = [Scenario]
    for part in loc:
        if isinstance(part, str) and STEP_KINDS.get(part) in current:
            current = [STEP_KINDS[part]]  # the discriminated union's tag
            continue
        nxt: list[Any] = []
        for ann in current:
            if isinstance(ann, type) and issubclass(ann, BaseModel) and isinstance(part, str):
                for name, info in ann.model_fields.items():
                    if part in (name, info.alias):
                        nxt.extend(_unwrap(info.annotation))
            elif isinstance(part, int) and typing.get_origin(ann) is tuple:
                nxt.extend(_unwrap(typing.get_args(ann)[0]))
        current = nxt
        if not current:
            return None
    models = [a for a in current if isinstance(a, type) and issubclass(a, BaseModel)]
    if len(models) != 1:
        return None
    return [info.alias or name for name, info in models[0].model_fields.items()]


_TYPE_WANTED = {
    "float_type": "a number",
    "int_type": "a whole number",
    "int_from_float": "a whole number",
    "bool_type": "true or false",
    "string_type": "text",
}


def format_error(error: ErrorDetails) -> str:
    """``"<field path>: <problem>"`` for one pydantic error."""
    loc = tuple(error["loc"])
    kind, msg, value = error["type"], error["msg"], error.get("input")
    path = _path(loc)
    if kind == "missing":
        return f"{path}: missing required field"
    if kind == "extra_forbidden":
        allowed = _allowed_fields(loc[:-1])
        known = f" (allowed: {', '.join(allowed)})" if allowed else ""
        return f"{path}: unknown field{known}"
    if kind == "union_tag_not_found":
        return f"{path}.do: missing step kind 'do' (one of: {', '.join(STEP_KINDS)})"
    if kind == "union_tag_invalid":
        tag = error.get("ctx", {}).get("tag", value)
        return f"{path}.do: unknown step kind {_short(tag)} (known: {', '.join(STEP_KINDS)})"
    if kind == "finite_number":
        return f"{path}: must be a finite number, got {_short(value)}"
    if kind in ("model_type", "model_attributes_type", "dict_type"):
        return f"{path}: must be a mapping, got {_yaml_type(value)}"
    if kind in _TYPE_WANTED:
        shown = str(value).lower() if isinstance(value, bool) else _short(value)
        return f"{path}: must be {_TYPE_WANTED[kind]}, got {_yaml_type(value)} {shown}"
    if kind in ("tuple_type", "list_type"):
        return f"{path}: must be a list, got {_yaml_type(value)}"
    if kind == "string_pattern_mismatch":
        return (
            f"{path}: must be a lower-case name of letters, digits, '_' and '-', "
            f"got {_short(value)}"
        )
    if kind == "value_error":
        return f"{path}: {msg.removeprefix('Value error, ')}"
    if kind == "assertion_error":
        return f"{path}: {msg.removeprefix('Assertion failed, ')}"
    return f"{path}: {msg[:1].lower()}{msg[1:]}, got {_short(value)}"
