"""What a garment's name says about its shape: sleeve length of a top, cut of a bottom.

A scenario's ``clothing.upper.type`` and ``clothing.lower.type`` are free text; the camera
needs to know what to draw. ``clothing.upper.sleeves`` (``long`` / ``short``) and
``clothing.lower.cut`` (``trousers`` / ``shorts`` / ``skirt`` / ``long_skirt``) say it
outright; when they are left out they are read from the type's words here (a t-shirt or a
polo shirt has short sleeves, "shorts" are shorts, a skirt or dress is a knee-length skirt, a
maxi or long skirt reaches the ankles; anything else has long sleeves and is trousers:
jeans, leggings, tights...).
"""

from __future__ import annotations

from typing import Literal

Sleeves = Literal["long", "short"]
Cut = Literal["trousers", "shorts", "skirt", "long_skirt"]
SLEEVES: tuple[str, ...] = ("long", "short")
CUTS: tuple[str, ...] = ("trousers", "shorts", "skirt", "long_skirt")

SHORT_SLEEVE_WORDS = ("t-shirt", "tshirt", "tee", "polo", "short sleeve", "short-sleeve",
                      "tank", "vest", "sleeveless")  # fmt: skip
LONG_SLEEVE_WORDS = ("long sleeve", "long-sleeve")
LONG_SKIRT_WORDS = ("long skirt", "maxi", "gown", "long dress", "robe")
SKIRT_WORDS = ("skirt", "dress")
SHORTS_WORDS = ("short",)


def sleeves_of(upper_type: str) -> str:
    """``"short"`` or ``"long"`` from a top's name (long unless a short-sleeved kind is named)."""
    t = upper_type.lower()
    if any(w in t for w in LONG_SLEEVE_WORDS):
        return "long"
    return "short" if any(w in t for w in SHORT_SLEEVE_WORDS) else "long"


def cut_of(lower_type: str) -> str:
    """The cut (:data:`CUTS`) a bottom's name says (trousers unless it names another)."""
    t = lower_type.lower()
    if any(w in t for w in LONG_SKIRT_WORDS):
        return "long_skirt"
    if any(w in t for w in SKIRT_WORDS):
        return "skirt"
    if any(w in t for w in SHORTS_WORDS):
        return "shorts"
    return "trousers"


CUT_WORDS = {"trousers": "trousers", "shorts": "shorts", "skirt": "skirt",
             "long_skirt": "long skirt"}  # fmt: skip
"""A garment name for each cut (what the laser's leg shapes read when ``cut`` overrides the
type's own words)."""


def laser_type(lower_type: str, cut: str) -> str:
    """The garment name the laser's leg shapes go by: the type itself when its words agree
    with the cut (so leggings stay narrow), else the cut's own name."""
    return lower_type if cut_of(lower_type) == cut else CUT_WORDS[cut]
