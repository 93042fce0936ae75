"""Score sheets (data files) and the referee interface.

A score sheet lists items as the RoboCup@Home sheets do: points per
occurrence, how often an item can be scored, and its kind (main, bonus,
penalty, deus). Penalties and deus-ex-machina items are stored with positive
points and subtracted. Each item may carry a ``judge``: a small mapping that a
referee (for example the simulator's) interprets to decide when the item is
scored; the executive never reads it.
"""

from __future__ import annotations

from collections.abc import Callable, Collection, Sequence
from dataclasses import dataclass
from functools import cache
from pathlib import Path
from typing import Any, Literal, Protocol

import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, model_validator

ItemKind = Literal["main", "bonus", "penalty", "deus"]


class ScoreSheetError(ValueError):
    """A score sheet file is missing or malformed."""


class ScoreItem(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    id: str
    kind: ItemKind
    points: int = Field(ge=0)
    times: int = Field(default=1, description="how often it can be scored; -1 = unlimited")
    what: str
    judge: dict[str, Any] | None = None
    needs: tuple[str, ...] = ()
    """Robot parts the item takes (e.g. ``arm``): a robot that does not declare them all in
    its capabilities cannot earn it (see :func:`attainable_points`)."""
    unjudgeable: str | None = None
    """Why no simulator can judge this item, by its nature (a referees' qualitative survey):
    the only reason besides ``needs`` that leaves an item out of :func:`attainable_points`."""

    @property
    def sign(self) -> int:
        return -1 if self.kind in ("penalty", "deus") else 1

    @property
    def max_points(self) -> int:
        """Largest positive contribution of this item (0 for penalties)."""
        return self.points * self.times if self.sign > 0 and self.times > 0 else 0


class ScoreSheet(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True)

    task: str
    rules: str
    source: str | None = Field(default=None, description="where the sheet was transcribed from")
    time_limit_s: float = Field(gt=0)
    items: tuple[ScoreItem, ...]

    @model_validator(mode="after")
    def _unique_ids(self) -> ScoreSheet:
        ids = [i.id for i in self.items]
        dup = sorted({i for i in ids if ids.count(i) > 1})
        if dup:
            raise ValueError(f"duplicate item ids: {', '.join(dup)}")
        return self

    @property
    def max_score(self) -> int:
        return sum(i.max_points for i in self.items)

    def item(self, item_id: str) -> ScoreItem:
        for it in self.items:
            if it.id == item_id:
                return it
        raise KeyError(f"score sheet {self.task}/{self.rules} has no item {item_id!r}")


def load_score_sheet(path: Path) -> ScoreSheet:
    """Load and validate a score sheet YAML file; errors name the file and field."""
    try:
        raw = yaml.safe_load(path.read_text(encoding="utf-8"))
    except OSError as exc:
        raise ScoreSheetError(f"{path}: cannot read score sheet: {exc.strerror}") from exc
    except yaml.YAMLError as exc:
        raise ScoreSheetError(f"{path}: not valid YAML: {exc}") from exc
    try:
        return ScoreSheet.model_validate(raw)
    except ValidationError as exc:
        where, msg = first_error(exc)
        raise ScoreSheetError(f"{path}: field {where}: {msg}") from exc


def sheet_loader(path: Path, rules: Sequence[str]) -> Callable[[str], ScoreSheet]:
    """A ``TaskDefinition.score_sheet`` for one sheet file valid under every rule set in
    ``rules``: the file is read once, on first use, and the sheet's ``rules`` set to the one
    asked for (ValueError for one not in ``rules``)."""
    known = tuple(rules)
    load = cache(lambda: load_score_sheet(Path(path)))

    def score_sheet(rule_set: str) -> ScoreSheet:
        if rule_set not in known:
            raise ValueError(
                f"{Path(path).name} supports rules {', '.join(known)}, not {rule_set!r}"
            )
        return load().model_copy(update={"rules": rule_set})

    return score_sheet


def first_error(exc: ValidationError, top: str = "(top level)") -> tuple[str, str]:
    """The first problem of a pydantic error: the dotted field path (``top`` if the whole
    object is wrong) and pydantic's message."""
    err = exc.errors()[0]
    return ".".join(str(p) for p in err["loc"]) or top, err["msg"]


@dataclass(frozen=True, slots=True)
class ItemScore:
    """How an item of the sheet was scored in one trial."""

    id: str
    kind: str
    count: int
    points: int  # signed total
    what: str


@dataclass(frozen=True, slots=True)
class ScoreSummary:
    score: int
    max_score: int
    items: tuple[ItemScore, ...]

    def as_json(self) -> list[dict[str, Any]]:
        return [
            {"id": i.id, "kind": i.kind, "count": i.count, "points": i.points, "what": i.what}
            for i in self.items
        ]


def summarise(sheet: ScoreSheet, counts: dict[str, int]) -> ScoreSummary:
    """Total a sheet given how often each item was awarded (capped at ``times``)."""
    items = []
    for it in sheet.items:
        n = counts.get(it.id, 0)
        if it.times >= 0:
            n = min(n, it.times)
        items.append(ItemScore(it.id, it.kind, n, it.sign * it.points * n, it.what))
    return ScoreSummary(sum(i.points for i in items), sheet.max_score, tuple(items))


def attainable_points(
    sheet: ScoreSheet, capabilities: Collection[str]
) -> tuple[int, dict[str, str]]:
    """What a robot with ``capabilities`` can earn on ``sheet``: the points of every positive
    item whose ``needs`` it declares, unless the item is ``unjudgeable`` by its nature (a
    referees' survey), and why each other positive item is out of reach. An item that merely
    has no judge yet stays attainable: the robot could earn it, the simulator does not award
    it yet, and the shares say so."""
    have = {str(c) for c in capabilities}
    total, missing = 0, {}
    for it in sheet.items:
        if it.max_points <= 0:
            continue
        lacking = [n for n in it.needs if n not in have]
        if lacking:
            missing[it.id] = f"needs {', '.join(lacking)}"
        elif it.unjudgeable:
            missing[it.id] = f"no simulator can judge it: {it.unjudgeable}"
        else:
            total += it.max_points
    return total, missing


class Referee(Protocol):
    """Scores a trial as it runs; the simulator's referee reads ground truth."""

    def summary(self) -> ScoreSummary:
        """The score so far."""
        ...

    def finish(self, t_s: float, outcome: str) -> ScoreSummary:
        """Judge the items decided at the end of the trial and return the final score."""
        ...
