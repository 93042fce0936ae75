"""Run-time task parameters: typed, validated values a task needs (names, drinks, places).

A task declares them as a :class:`TaskParams` subclass (a frozen pydantic model) in
``TaskDefinition.params``. Values come from two places, later ones winning field by field:

1. the scenario (the simulator's ``trial.params`` mapping; an adapter offers them through an
   optional ``task_params()`` method of its session);
2. the caller: ``athome run TASK --param NAME=VALUE`` or ``Runner(..., params={...})``.

They are what the team tells the robot before a trial (the operator's list of drinks, the
robot's name, where to wait), never ground truth read from the simulator. Every problem is a
:class:`ParamsError` naming the task and the field.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, Any

import yaml
from pydantic import BaseModel, ConfigDict, ValidationError

if TYPE_CHECKING:
    from executive.task import TaskDefinition


class ParamsError(ValueError):
    """Task parameters are unknown or invalid; the message is one line naming the field."""


class TaskParams(BaseModel):
    """Base of a task's parameter model: unknown names are refused, values are frozen."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


def parse_param_args(items: Sequence[str]) -> dict[str, Any]:
    """``["name=Anna", "drinks=[cola, water]"]`` -> ``{"name": "Anna", "drinks": [...]}``.

    A value starting with ``[`` or ``{`` is read as a YAML flow list or mapping; anything else
    stays text, and the task's model converts it (``"3"`` to an int field, ``"true"`` to a
    bool field). A name given twice keeps the last value.
    """
    out: dict[str, Any] = {}
    for item in items:
        name, sep, value = item.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ParamsError(f"--param {item!r}: expected NAME=VALUE")
        text = value.strip()
        if text.startswith(("[", "{")):
            try:
                out[name] = yaml.safe_load(text)
            except yaml.YAMLError as exc:
                problem = " ".join(str(getattr(exc, "problem", exc) or exc).split())
                raise ParamsError(
                    f"--param {name}: not a valid list or mapping ({problem})"
                ) from None
        else:
            out[name] = value
    return out


def _where(loc: tuple[int | str, ...]) -> str:
    return "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in loc).lstrip(".")


def validate_params(
    task: TaskDefinition,
    *layers: Mapping[str, Any] | None,
    sources: Sequence[str] = (),
) -> TaskParams | None:
    """The task's parameters from ``layers`` (later ones override earlier ones by name).

    None for a task without a parameter model (then every layer must be empty).
    ``sources`` names the layers in the same order (e.g. ``"scenario house.yaml"``,
    ``"--param"``): an error then also says where the refused value came from.
    """
    merged: dict[str, Any] = {}
    for layer in layers:
        if layer:
            merged.update(layer)
    model = task.params
    if model is None:
        if merged:
            raise ParamsError(
                f"task {task.name!r} takes no parameters, got {', '.join(sorted(merged))}"
            )
        return None
    try:
        return model.model_validate(merged)
    except ValidationError as exc:
        err = exc.errors(include_url=False)[0]
        where = _where(tuple(err["loc"])) or "(all)"
        if err["type"] == "missing":
            msg = "missing required parameter"
        elif err["type"] == "extra_forbidden":
            msg = f"unknown parameter (known: {', '.join(model.model_fields)})"
        else:
            msg = err["msg"]
            if "input" in err and err["type"] not in ("missing",):
                msg += f", got {err['input']!r}"
        n = len(exc.errors()) - 1
        more = f" (and {n} more problem{'s' if n > 1 else ''})" if n else ""
        origin = _origin(err["loc"][0] if err["loc"] else None, layers, sources)
        raise ParamsError(f"task {task.name!r}: parameter {where}: {msg}{more}{origin}") from None


def _origin(
    field: int | str | None, layers: Sequence[Mapping[str, Any] | None], sources: Sequence[str]
) -> str:
    """``; from SOURCE`` for the last layer that gave ``field``; empty when unknown."""
    for layer, source in reversed(list(zip(layers, sources, strict=False))):
        if layer and field in layer:
            return f"; from {source}"
    return ""


def params_json(params: BaseModel | None) -> dict[str, Any]:
    """JSON-ready values of ``params`` (``{}`` for none), as the trace's meta records them."""
    return {} if params is None else params.model_dump(mode="json")
