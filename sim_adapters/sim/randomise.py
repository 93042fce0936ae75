"""Per-trial randomisation of a scenario with a host and guests, drawn from the trial's seed.

``athome eval`` runs trial ``S`` as ``athome run TASK --scenario FILE --seed S``: both build the
simulator through :func:`randomise_scenario`, so the same seed gives the same people, seats,
lighting and speech noise (and then the same trace). What is drawn (:class:`Ranges` holds the
ranges):

- names of the host and the guests: distinct names from the task's list; drinks (distinct)
  and interests (independent, so two people may share one) from the task's lists; every
  ``answers`` text, ``say`` text and ``wait_for_robot_to_say`` phrase naming the old value
  names the new one (and so does a ``lead_robot`` step's ``when_asked``);
- clothing colours (guests' tops all different), heights; each person's top (long or short
  sleeves) and bottom (trousers, shorts or a skirt) with a matching garment name, on a stream
  of their own (``SeedSequence(seed)``'s child (6, 1)), so adding them moved no other draw;
- the guests' arrival times (each ``arrive`` ``t_s`` scaled by 0.75..1.25, order kept, at
  least 10 s apart);
- which seat the host (and anyone else not a guest) sits on, among the seats of the room of
  the seat written in the scenario (seats a guest is scripted to take stay free);
- 0, 1 or 2 passive people seated in that room (always leaving a seat per guest);
- each room's brightness (x 0.75..1.25) and colour temperature (+-600 K);
- the speech error rate (0.1..0.3, the issue's "speech error 0.2" on average);
- which drinks stand in the beverage-table slots.

The draw runs on its own stream of the trial's seed (``SeedSequence(seed)``'s child 6; the
world's six children 0-5 are unchanged), so a scenario run as written (``--as-written``,
``trial.randomise: false``) has exactly the noise it had before randomisation existed. The
robot side sees none of it: the new host's name, drink and interest reach the task only as
the task parameters it declares for announcing the host (``TrialVocabulary.host_params``),
what a team is told before a test.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Any

import numpy as np
from pydantic import ValidationError

from executive.adapter import ScenarioError, TrialVocabulary
from sim_adapters.sim.scenario.schema import Scenario

STREAM = 6
"""The draw's child of the trial's ``SeedSequence`` (the world uses children 0-5)."""

CLOTHING_COLOURS = (
    "black", "white", "grey", "red", "darkred", "orange", "yellow", "green", "darkgreen",
    "blue", "navy", "lightblue", "purple", "pink", "brown", "beige",
)  # fmt: skip
SHOE_COLOURS = ("black", "white", "brown", "grey")
HAIR = ("black", "brown", "blond", "red", "grey")
TOPS = {"long": ("sweater", "shirt", "hoodie", "jacket"), "short": ("t-shirt", "polo shirt")}
BOTTOMS = {"trousers": ("trousers", "jeans"), "shorts": ("shorts",), "skirt": ("skirt",)}
GARMENT_STREAM = (STREAM, 1)
"""The garment kinds' own child of the trial's ``SeedSequence``."""
PASSIVE_NAMES = ("Dana", "Kai", "Noa", "Rene", "Toni", "Yuri")
"""Passive people's names (any in the task's list are left out, so none can be introduced)."""
SEAT_FRONT_M = 0.5
"""A passive person starts this far in front of their seat [m], then sits down."""
ATTEMPTS = 12
"""Draws tried before giving up on a scenario (a draw can put a passive person in the way)."""


@dataclass(frozen=True)
class Ranges:
    height_m: tuple[float, float, float] = (1.72, 0.09, 0.0)  # mean, sd (clipped 1.5..1.95)
    arrival_scale: tuple[float, float] = (0.75, 1.25)
    arrival_gap_s: float = 10.0
    brightness_scale: tuple[float, float] = (0.75, 1.25)
    colour_temperature_k: float = 600.0
    speech_error_rate: tuple[float, float] = (0.1, 0.3)
    passive_people: tuple[float, float, float] = (0.5, 0.3, 0.2)  # P(0), P(1), P(2)
    short_sleeves: float = 0.5
    bottoms: tuple[float, float, float] = (0.5, 0.25, 0.25)  # trousers, shorts, skirt


RANGES = Ranges()


def randomises(scenario: Scenario) -> bool:
    """Whether the scenario has what a randomised trial needs: a host and a guest, and no
    ``trial.randomise: false``."""
    trial = scenario.trial
    if trial is not None and trial.randomise is False:
        return False
    roles = {p.role for p in scenario.people}
    return "host" in roles and "guest" in roles


def randomise_scenario(
    scenario: Scenario, seed: int, vocabulary: TrialVocabulary, ranges: Ranges = RANGES
) -> tuple[Scenario, dict[str, Any]]:
    """The scenario of trial ``seed`` and a summary of what was drawn (for the trace).

    Deterministic in ``(scenario, seed, vocabulary)``. ScenarioError if no draw of
    :data:`ATTEMPTS` gives a valid scenario (the last problem named).
    """
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(STREAM,)))
    garments = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=GARMENT_STREAM))
    base = scenario.model_dump(by_alias=True)
    problem = ""
    for attempt in range(ATTEMPTS):
        data, summary = _draw(base, scenario, rng, vocabulary, ranges, passive=attempt < 8)
        for p in data["people"]:
            _garment_kinds(p, garments, ranges)
        summary["garments"] = {p["id"]: [p["clothing"]["upper"]["sleeves"],
                                         p["clothing"]["lower"]["cut"]]
                               for p in data["people"]}  # fmt: skip
        try:
            return Scenario.model_validate(data), summary
        except (ValidationError, ScenarioError) as exc:
            problem = " ".join(str(exc).split())[:300]
    raise ScenarioError(f"{scenario.name}: no valid randomised trial for seed {seed}: {problem}")


# --------------------------------------------------------------------------- the draw


def _draw(
    base: dict[str, Any],
    scenario: Scenario,
    rng: np.random.Generator,
    vocab: TrialVocabulary,
    r: Ranges,
    *,
    passive: bool,
) -> tuple[dict[str, Any], dict[str, Any]]:
    import copy

    data = copy.deepcopy(base)
    data["people"] = people = list(data["people"])
    speaking = [p for p in people if p["role"] in ("host", "guest")]
    summary: dict[str, Any] = {"seed_stream": STREAM}

    # names, drinks, interests
    replace: dict[int, dict[str, str]] = {}
    names = _pick(rng, vocab.names, len(speaking))
    drinks = _pick(rng, vocab.drinks, len(speaking)) if vocab.drinks else []
    for i, p in enumerate(speaking):
        old = {"name": p["name"], "drink": p.get("drink"), "interest": p.get("interest")}
        p["name"] = names[i] if i < len(names) else p["name"]
        if i < len(drinks):
            p["drink"] = drinks[i]
        if vocab.interests:
            p["interest"] = str(rng.choice(vocab.interests))
        replace[id(p)] = {
            str(old[k]): str(p[k]) for k in old if old[k] and p.get(k) and old[k] != p[k]
        }
    for p in people:
        _dress(p, rng, r)
    _distinct_tops([p for p in people if p["role"] == "guest"], rng)
    for p in speaking:
        _rename_texts(p, replace[id(p)])

    _arrivals([p for p in people if p["role"] == "guest"], rng, r)
    seats = _seats(scenario, people, rng, r, vocab, passive=passive)
    summary.update(seats)
    for room in data["arena"]["rooms"]:
        light = room["lighting"]
        lo, hi = r.brightness_scale
        light["brightness"] = _round(min(2.0, max(0.2, light["brightness"] * rng.uniform(lo, hi))))
        dk = rng.uniform(-r.colour_temperature_k, r.colour_temperature_k)
        light["colour_temperature_k"] = _round(
            min(10000.0, max(2000.0, light["colour_temperature_k"] + dk))
        )
    lo, hi = r.speech_error_rate
    data["speech"]["error_rate"] = _round(rng.uniform(lo, hi))
    table = data["arena"]["drinks"]
    if table and vocab.drinks:
        for slot, name in zip(table, _pick(rng, vocab.drinks, len(table)), strict=False):
            slot["name"] = name

    host_params = {
        param: p[field]
        for p in speaking
        if p["role"] == "host"
        for field, param in vocab.host_params
        if p.get(field)
    }
    if host_params:
        trial = data.get("trial") or {}
        trial["params"] = {**(trial.get("params") or {}), **host_params}
        data["trial"] = trial
    summary["people"] = [
        {k: p.get(k) for k in ("id", "role", "name", "drink", "interest", "height_m")}
        | {"upper": p["clothing"]["upper"]["colour"], "lower": p["clothing"]["lower"]["colour"]}
        | {"arrive_s": _arrive_t(p)}
        for p in people
    ]
    summary["speech_error_rate"] = data["speech"]["error_rate"]
    summary["drinks_on_table"] = [d["name"] for d in table]
    return data, summary


def _pick(rng: np.random.Generator, pool: tuple[str, ...], n: int) -> list[str]:
    """``n`` distinct values of ``pool`` (fewer if it is shorter), in drawn order."""
    unique = list(dict.fromkeys(pool))
    if not unique:
        return []
    idx = rng.permutation(len(unique))[: min(n, len(unique))]
    return [unique[int(i)] for i in idx]


def _round(x: float) -> float:
    return float(round(float(x), 3))


def _dress(p: dict[str, Any], rng: np.random.Generator, r: Ranges) -> None:
    clothing = p["clothing"]
    clothing["upper"]["colour"] = str(rng.choice(CLOTHING_COLOURS))
    clothing["lower"]["colour"] = str(rng.choice(CLOTHING_COLOURS))
    clothing["shoes_colour"] = str(rng.choice(SHOE_COLOURS))
    mean, sd, _ = r.height_m
    if p.get("walking_aid", "none") != "wheelchair":
        p["height_m"] = _round(min(1.95, max(1.5, rng.normal(mean, sd))))


def _garment_kinds(p: dict[str, Any], rng: np.random.Generator, r: Ranges) -> None:
    """The person's top sleeves and bottom cut, written out, with a garment name to match."""
    upper, lower = p["clothing"]["upper"], p["clothing"]["lower"]
    sleeves = "short" if rng.random() < r.short_sleeves else "long"
    cut = str(rng.choice(list(BOTTOMS), p=list(r.bottoms)))
    upper["sleeves"], upper["type"] = sleeves, str(rng.choice(TOPS[sleeves]))
    lower["cut"], lower["type"] = cut, str(rng.choice(BOTTOMS[cut]))


def _distinct_tops(guests: list[dict[str, Any]], rng: np.random.Generator) -> None:
    """Guests' tops all differ (so "the guest in the red top" names one person)."""
    used: set[str] = set()
    for g in guests:
        colour = g["clothing"]["upper"]["colour"]
        if colour in used:
            free = [c for c in CLOTHING_COLOURS if c not in used]
            colour = str(rng.choice(free)) if free else colour
            g["clothing"]["upper"]["colour"] = colour
        used.add(colour)


def _rename_texts(p: dict[str, Any], replace: dict[str, str]) -> None:
    """Texts the person says or waits to hear name the drawn values, not the written ones."""
    if not replace:
        return
    pattern = re.compile(
        r"\b(" + "|".join(re.escape(k) for k in sorted(replace, key=len, reverse=True)) + r")\b",
        re.IGNORECASE,
    )
    lower = {k.lower(): v for k, v in replace.items()}

    def sub(text: str) -> str:
        return pattern.sub(lambda m: lower[m.group(1).lower()], text)

    p["answers"] = {k: sub(v) for k, v in (p.get("answers") or {}).items()}
    for step in p.get("script") or ():
        if step.get("do") == "say":
            step["text"] = sub(step["text"])
        elif step.get("do") == "wait_for_robot_to_say":
            step["any_of"] = [sub(t) for t in step["any_of"]]
        elif step.get("do") == "lead_robot" and step.get("when_asked"):
            step["when_asked"] = [sub(t) for t in step["when_asked"]]


def _arrive_t(p: dict[str, Any]) -> float | None:
    for step in p.get("script") or ():
        if step.get("do") == "arrive":
            return step.get("t_s")
    return None


def _arrivals(guests: list[dict[str, Any]], rng: np.random.Generator, r: Ranges) -> None:
    """Scale each guest's arrival time, keeping the written order and a minimum gap."""
    steps = [
        step
        for g in guests
        for step in (g.get("script") or ())
        if step.get("do") == "arrive" and step.get("t_s") is not None
    ]
    order = sorted(range(len(steps)), key=lambda i: steps[i]["t_s"])
    last = -math.inf
    lo, hi = r.arrival_scale
    for i in order:
        t = steps[i]["t_s"] * rng.uniform(lo, hi)
        t = max(t, last + r.arrival_gap_s, 0.0) if last > -math.inf else max(t, 0.0)
        steps[i]["t_s"] = _round(t)
        last = steps[i]["t_s"]


def _seats(
    scenario: Scenario,
    people: list[dict[str, Any]],
    rng: np.random.Generator,
    r: Ranges,
    vocab: TrialVocabulary,
    *,
    passive: bool,
) -> dict[str, Any]:
    """Move the seated non-guests to drawn seats of their room; add passive people."""
    seat_room = {s.id: f.room for f in scenario.arena.furniture for s in f.seats}
    seat_pose = {s.id: (s.at, s.facing_rad) for f in scenario.arena.furniture for s in f.seats}
    movers: list[tuple[dict[str, Any], dict[str, Any]]] = []  # (person, sit step) to move
    kept: set[str] = set()  # seats named by steps we keep (guests')
    for p in people:
        for step in p.get("script") or ():
            if step.get("do") == "sit" and step.get("seat"):
                if p["role"] != "guest":
                    movers.append((p, step))
                else:
                    kept.add(step["seat"])
    if not movers:
        return {"seats_taken": []}
    room = seat_room[movers[0][1]["seat"]]
    in_room = [s for s, rm in seat_room.items() if rm == room and s not in kept]
    guests = sum(1 for p in people if p["role"] == "guest")
    free_after = len(in_room) - len(movers) - guests
    n_passive = int(rng.choice(3, p=list(r.passive_people))) if passive else 0
    n_passive = max(0, min(n_passive, free_after))
    chosen = [in_room[int(i)] for i in rng.permutation(len(in_room))]
    taken = chosen[: len(movers) + n_passive]
    for (p, step), seat in zip(movers, taken, strict=False):
        if step["seat"] != seat and p.get("start") is not None:
            p["start"] = _front_of(seat_pose[seat])  # they start in front of their seat
        step["seat"] = seat
    taken_ids = set(taken)
    ids = {p["id"] for p in people}
    names = [n for n in PASSIVE_NAMES if n not in set(vocab.names)]
    for k, seat in enumerate(taken[len(movers) :]):
        pid = next(f"passive_{j}" for j in range(k + 1, 100) if f"passive_{j}" not in ids)
        ids.add(pid)
        person = {
            "id": pid,
            "name": names[k % len(names)] if names else f"Person {k + 1}",
            "role": "passive",
            "clothing": {
                "upper": {"colour": "grey", "type": "sweater"},
                "lower": {"colour": "black", "type": "trousers"},
                "shoes_colour": "black",
            },
            "height_m": 1.7,
            "age_range": (25, 60),
            "hair_colour": str(rng.choice(HAIR)),
            "start": _front_of(seat_pose[seat]),
            "script": [{"do": "sit", "seat": seat}],
        }
        _dress(person, rng, r)
        people.append(person)
    return {"seats_taken": sorted(taken_ids), "passive_people": n_passive, "room": room}


def _front_of(seat: tuple[tuple[float, float], float]) -> tuple[float, float, float]:
    """A standing pose :data:`SEAT_FRONT_M` in front of a seat, facing the way it faces."""
    (x, y), facing = seat
    return (
        _round(x + SEAT_FRONT_M * math.cos(facing)),
        _round(y + SEAT_FRONT_M * math.sin(facing)),
        _round(facing),
    )
