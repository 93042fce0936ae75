"""Clothing types as the camera draws them: bare forearms and shins, a flared skirt; the
scenario fields that say so and what they default to."""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np
import pytest
from pydantic import ValidationError
from sim_body_helpers import body, params

from sim_adapters.sim.body import Posture, body_capsules, body_leg_shape, body_params, laser_scene
from sim_adapters.sim.scenario.garments import cut_of, laser_type, sleeves_of
from sim_adapters.sim.scenario.schema import PersonSpec

SKIN = (216, 163, 124)


def _spec(upper: dict[str, str], lower: dict[str, str]) -> PersonSpec:
    return PersonSpec.model_validate(
        {"id": "ann", "name": "Ann", "role": "passive",
         "clothing": {"upper": {"colour": "red", **upper}, "lower": {"colour": "navy", **lower},
                      "shoes_colour": "white"},
         "height_m": 1.7, "age_range": [20, 30], "hair_colour": "blond", "start": None}
    )  # fmt: skip


@pytest.mark.parametrize(
    ("words", "sleeves"),
    [("t-shirt", "short"), ("polo shirt", "short"), ("Tank top", "short"), ("sweater", "long"),
     ("shirt", "long"), ("long-sleeve t-shirt", "long"), ("hoodie", "long")],
)  # fmt: skip
def test_sleeves_from_the_type_words(words: str, sleeves: str) -> None:
    assert sleeves_of(words) == sleeves


@pytest.mark.parametrize(
    ("words", "cut"),
    [("jeans", "trousers"), ("leggings", "trousers"), ("cargo shorts", "shorts"),
     ("skirt", "skirt"), ("summer dress", "skirt"), ("long skirt", "long_skirt"),
     ("maxi dress", "long_skirt")],
)  # fmt: skip
def test_cut_from_the_type_words(words: str, cut: str) -> None:
    assert cut_of(words) == cut


def test_scenario_fields_default_from_the_type_and_override_it() -> None:
    p = body_params(_spec({"type": "t-shirt"}, {"type": "jeans"}))
    assert (p.sleeves, p.cut, p.lower_type) == ("short", "trousers", "jeans")
    q = body_params(
        _spec({"type": "t-shirt", "sleeves": "long"}, {"type": "jeans", "cut": "shorts"})
    )
    assert (q.sleeves, q.cut) == ("long", "shorts")
    assert q.lower_type == "shorts", "the laser sees what the cut says: bare legs"
    leggings = body_params(_spec({"type": "top"}, {"type": "leggings", "cut": "trousers"}))
    assert leggings.lower_type == "leggings", "agreeing words are kept for the laser"
    assert laser_type("skirt", "trousers") == "trousers"


@pytest.mark.parametrize(
    ("field", "value"), [("sleeves", "half"), ("cut", "kilt"), ("sleeves", True)]
)
def test_scenario_rejects_unknown_kinds(field: str, value: object) -> None:
    upper: dict[str, object] = {"type": "shirt"}
    lower: dict[str, object] = {"type": "jeans"}
    (upper if field == "sleeves" else lower)[field] = value
    with pytest.raises(ValidationError) as info:
        _spec(upper, lower)  # type: ignore[arg-type]
    assert field in str(info.value)


def _colours(b: object) -> dict[str, tuple[int, int, int]]:
    return {c.part: c.rgb for c in body_capsules(b)}  # type: ignore[arg-type]


def test_short_sleeves_bare_the_forearms_and_shorts_the_shins() -> None:
    long = _colours(body())
    assert long["forearm_r"] == (255, 0, 0) and long["shin_l"] == (0, 0, 255)
    bare = _colours(body(p=replace(params(), sleeves="short", cut="shorts")))
    assert bare["forearm_r"] == bare["forearm_l"] == SKIN
    assert bare["shin_r"] == bare["shin_l"] == SKIN
    assert bare["upper_arm_r"] == (255, 0, 0) and bare["thigh_l"] == (0, 0, 255)


def _panels(b: object) -> list[object]:
    return [c for c in body_capsules(b) if c.part == "skirt"]  # type: ignore[arg-type]


def test_a_skirt_flares_wider_than_the_thighs_and_ends_at_the_knees() -> None:
    p = replace(params(), cut="skirt")
    b = body(p=p)
    caps = {c.part: c for c in body_capsules(b)}
    panels = _panels(b)
    assert len(panels) == 8 and caps["shin_r"].rgb == SKIN and caps["thigh_r"].rgb == (0, 0, 255)
    hem = np.array([c.b_m for c in panels])  # type: ignore[attr-defined]
    thighs_out = max(abs(caps[t].b_m[1]) + caps[t].radius_m for t in ("thigh_r", "thigh_l"))
    assert np.abs(hem[:, 1]).max() > thighs_out + 0.04, "the hem reaches beyond the thighs"
    assert np.abs(hem[:, 0]).max() > caps["thigh_r"].radius_m + 0.04, "front and back too"
    knee_z = caps["thigh_r"].b_m[2]
    assert np.allclose(hem[:, 2], knee_z, atol=0.02), "a knee-length hem"
    long = np.array([c.b_m for c in _panels(body(p=replace(p, cut="long_skirt")))])  # type: ignore[attr-defined]
    assert long[:, 2].max() < 0.2, "a long skirt's hem is near the ankles"
    seated = np.array([c.b_m for c in _panels(body(p=p, posture=Posture.SITTING))])  # type: ignore[attr-defined]
    assert seated[:, 0].mean() > 0.3, "a seated skirt lies over the lap toward the knees"
    assert not _panels(body(p=replace(p, cut="shorts")))


def test_the_laser_does_not_see_the_skirt_panels() -> None:
    p = replace(params(), cut="skirt", lower_type="skirt")
    with_panels = laser_scene([body(p=p)], 0.5)
    without = laser_scene([body(p=replace(p, cut="trousers"))], 0.5)
    assert np.array_equal(with_panels.circles, without.circles)
    assert np.array_equal(with_panels.outlines, without.outlines)
    assert body_leg_shape(body(p=p)).kind == "bare"
    assert math.isfinite(float(with_panels.outlines.sum()))
