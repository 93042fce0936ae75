"""Scenario overrides in Python: derive a scenario from another without writing a file.

Every derived scenario goes through the same validation as a file: the override is deep-merged
onto the base's YAML form (mappings key by key, lists replaced, exactly like ``extends``),
and the result is parsed by the simulator's loader, so a bad override is a
:class:`~executive.adapter.ScenarioError` naming the field, as a bad file would be::

    base = load("apartment_inspection")
    quiet = derive(base, {"speech": {"error_rate": 0.0}})
    closed = door_stays_closed(base, "entrance")
    mute = never_speaks(base, "referee")
    shy = never_answers(load("apartment"), "guest_1")
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any

import yaml
from pydantic import BaseModel

from executive.adapter import ScenarioError
from sim_adapters.sim.scenario import (
    Scenario,
    deep_merge,
    load_scenario,
    parse_scenario,
    resolve_scenario,
)

__all__ = [
    "Scenario",
    "ScenarioError",
    "derive",
    "door_stays_closed",
    "edit_people",
    "load",
    "never_answers",
    "never_speaks",
    "scenario_data",
    "without_person",
    "write_scenario",
]


def load(name_or_path: str | Path) -> Scenario:
    """A shipped scenario by name, or a scenario file."""
    return load_scenario(resolve_scenario(name_or_path))


def scenario_data(scenario: Scenario) -> dict[str, Any]:
    """The scenario as the plain mapping a YAML file would hold (field aliases, no defaults
    left out, so it reloads to an equal scenario)."""
    # warnings off: pydantic warns (wrongly) that a script step's [x, y] target, a
    # PlainValidator union, serialises to a list; a list is what the YAML file holds.
    return scenario.model_dump(mode="json", by_alias=True, warnings=False)


def _parse(data: Mapping[str, Any], source: str) -> Scenario:
    text = yaml.safe_dump(dict(data), sort_keys=False, allow_unicode=True)
    return parse_scenario(text, source)


def _plain(value: Any) -> Any:
    """``value`` with scenario models (``SpeechSpec(...)``, ``PersonSpec(...)``) turned into
    the mappings a file would hold, so overrides may be typed objects as well as data."""
    if isinstance(value, BaseModel):
        return value.model_dump(mode="json", by_alias=True, warnings=False)
    if isinstance(value, Mapping):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_plain(v) for v in value]
    return value


def derive(base: Scenario, override: Mapping[str, Any], *, name: str | None = None) -> Scenario:
    """``base`` with ``override`` deep-merged onto it (as ``extends`` does), validated.

    Values may be plain data or scenario models (``{"speech": SpeechSpec(error_rate=0)}``; a
    model replaces the whole mapping it stands for, defaults included). ``name`` renames the
    result (default: ``<base>+override``).
    """
    data = deep_merge(scenario_data(base), _plain(dict(override)))
    data["name"] = name or str(override.get("name") or f"{base.name}+override")
    return _parse(data, f"<derived from {base.name}>")


def edit_people(
    base: Scenario,
    edit: Callable[[dict[str, Any]], dict[str, Any] | None],
    *,
    name: str,
) -> Scenario:
    """``base`` with each person's mapping replaced by ``edit(person)`` (None drops them)."""
    people = [p for p in (edit(dict(p)) for p in scenario_data(base)["people"]) if p is not None]
    return derive(base, {"people": people}, name=name)


def _checked(base: Scenario, person_id: str, what: str) -> None:
    try:
        base.person(person_id)
    except KeyError as exc:
        raise ScenarioError(f"<derived from {base.name}>: {what}: {exc.args[0]}") from None


def never_answers(base: Scenario, person_id: str) -> Scenario:
    """The person never answers the robot's questions (``answers_questions: false``); their
    own scripted ``say`` steps stay."""
    _checked(base, person_id, "never_answers")

    def deaf(p: dict[str, Any]) -> dict[str, Any]:
        return {**p, "answers_questions": False} if p["id"] == person_id else p

    return edit_people(base, deaf, name=f"{base.name}+{person_id}-no-answers")


def never_speaks(base: Scenario, person_id: str) -> Scenario:
    """The person says nothing at all: their ``say`` steps are dropped (a referee who never
    says "continue", a guest who never greets) and they answer no question."""
    _checked(base, person_id, "never_speaks")

    def mute(p: dict[str, Any]) -> dict[str, Any]:
        if p["id"] == person_id:
            p = {**p, "answers_questions": False}
            p["script"] = [s for s in p["script"] if s["do"] != "say"]
        return p

    return edit_people(base, mute, name=f"{base.name}+{person_id}-silent")


def door_stays_closed(base: Scenario, door: str) -> Scenario:
    """Door ``door`` is closed at the start and nobody opens it (``open_door`` steps for it are
    dropped; a person who would ``leave`` through it keeps their step and opens it then)."""
    doors = scenario_data(base)["arena"]["doors"]
    if not any(d["name"] == door for d in doors):
        known = ", ".join(d["name"] for d in doors) or "none"
        raise ScenarioError(
            f"<derived from {base.name}>: door_stays_closed: no door {door!r} (known: {known})"
        )
    doors = [{**d, "open": False} if d["name"] == door else d for d in doors]
    people = []
    for p in scenario_data(base)["people"]:
        p["script"] = [s for s in p["script"] if not (s["do"] == "open_door" and s["door"] == door)]
        people.append(p)
    return derive(
        base, {"arena": {"doors": doors}, "people": people}, name=f"{base.name}+{door}-closed"
    )


def without_person(base: Scenario, person_id: str) -> Scenario:
    """``base`` without person ``person_id``."""
    _checked(base, person_id, "without_person")
    return edit_people(
        base, lambda p: None if p["id"] == person_id else p, name=f"{base.name}-{person_id}"
    )


def write_scenario(scenario: Scenario, path: Path) -> Path:
    """Write ``scenario`` as a self-contained YAML file (no ``extends``) that loads back to an
    equal scenario; returns ``path``."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    text = yaml.safe_dump(scenario_data(scenario), sort_keys=False, allow_unicode=True)
    path.write_text(
        f"# written by athome.testing: the scenario {scenario.name!r}\n{text}", encoding="utf-8"
    )
    return path
