"""A person's description from several frames: fused traits and the sentence a robot says.

Seed 000 describes a person by posture and clothing colours gathered over several
detections. :func:`fuse_description` takes the :class:`~.percept.PersonPercept` s of ONE
person (one per frame) and keeps, per trait, the value most frames agree on: the posture by
majority over the frames that decided one, each garment's colour name ("dark blue") by
majority over the frames that saw the garment, falling back to the basic colour ("blue")
when no full name reaches ``min_share`` of them. The hair colour and the height
(:mod:`.head_traits`) are fused the same way. A trait seen in fewer than ``min_frames``
frames is left out (``None``): the description says only what the robot perceived.

:func:`describe_sentence` words it: "Robin is tall, wearing a green top and black
trousers, with blond hair, standing near the sofa" (an average height is not mentioned).
The garment types (sleeve length; trousers, shorts or a skirt,
:mod:`skills.perception.clothing`) are fused by majority like the colours, over the frames
that decided one: "wearing a short-sleeved red shirt and blue shorts". A type not perceived
leaves the neutral "top"; the legs are then still called "trousers".
"""

from __future__ import annotations

from collections import Counter
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np

from skills.perception.camera.head_traits import height_class
from skills.perception.camera.percept import PersonPercept
from skills.perception.camera.posture import BodyPosture
from skills.perception.clothing.garment_words import garment_word
from skills.perception.colour.colour_names import ColourName

MIN_SHARE = 0.5
"""A colour name must be the one of at least this share of the frames that saw the garment
(else the basic colour is voted on instead)."""
MIN_FRAMES = 2
"""A trait seen in fewer frames than this is not reported."""


@dataclass(frozen=True, slots=True)
class PersonDescription:
    """What the robot perceived of one person over ``frames`` frames; ``None``: not perceived
    (or the frames did not agree)."""

    frames: int
    posture: str | None = None
    upper_colour: str | None = None
    lower_colour: str | None = None
    hair_colour: str | None = None
    glasses: bool | None = None
    height_class: str | None = None
    height_m: float | None = None
    upper_type: str | None = None
    """``short-sleeved`` / ``long-sleeved`` (:mod:`skills.perception.clothing`)."""
    lower_type: str | None = None
    """``trousers`` / ``shorts`` / ``skirt``."""

    def traits(self) -> dict[str, str | bool | float]:
        """The perceived traits only, by name (for events and the world model)."""
        out: dict[str, str | bool | float] = {}
        for key in ("posture", "upper_colour", "upper_type", "lower_colour", "lower_type",
                    "hair_colour", "glasses", "height_class", "height_m"):  # fmt: skip
            value = getattr(self, key)
            if value is not None:
                out[key] = value
        return out


def _vote(values: Iterable[str], min_frames: int) -> tuple[str | None, float]:
    """The most common value (ties: the one seen first) and its share; None below
    ``min_frames`` votes in all."""
    counts = Counter(values)
    total = sum(counts.values())
    if total < min_frames:
        return None, 0.0
    value, n = counts.most_common(1)[0]
    return value, n / total


def fuse_colour(
    colours: Sequence[ColourName | None], min_share: float = MIN_SHARE, min_frames: int = MIN_FRAMES
) -> str | None:
    """The colour most frames saw ("dark blue"), else their basic colour ("blue"), else None."""
    seen = [c for c in colours if c is not None]
    name, share = _vote((c.name for c in seen), min_frames)
    if name is not None and share >= min_share:
        return name
    basic, share = _vote((c.basic for c in seen), min_frames)
    return basic if basic is not None and share >= min_share else None


def fuse_description(
    percepts: Sequence[PersonPercept],
    min_share: float = MIN_SHARE,
    min_frames: int = MIN_FRAMES,
    *,
    hair_colours: Sequence[str | None] = (),
    statures_m: Sequence[float | None] = (),
) -> PersonDescription:
    """One person's percepts (one per frame) fused into a description (see the module).

    ``hair_colours`` and ``statures_m`` are the same frames' hair words and standing heights
    (:mod:`.head_traits`; ``None`` where a frame gave none): the hair by majority like a
    garment, the height as the median of at least ``min_frames`` estimates, then its class.
    """
    postures = [p.posture.value for p in percepts if p.posture is not BodyPosture.UNKNOWN]
    posture, share = _vote(postures, min_frames)
    hair, hair_share = _vote([h for h in hair_colours if h is not None], min_frames)
    heights = [h for h in statures_m if h is not None]
    height = float(np.median(heights)) if len(heights) >= min_frames else None
    tops = [garment_word(p.garments.upper_type, "upper") for p in percepts]
    bottoms = [garment_word(p.garments.lower_type, "lower") for p in percepts]
    top, top_share = _vote([t for t in tops if t is not None], min_frames)
    bottom, bottom_share = _vote([b for b in bottoms if b is not None], min_frames)
    return PersonDescription(
        frames=len(percepts),
        posture=posture if share >= min_share else None,
        upper_colour=fuse_colour([p.upper_colour for p in percepts], min_share, min_frames),
        lower_colour=fuse_colour([p.lower_colour for p in percepts], min_share, min_frames),
        hair_colour=hair if hair_share >= min_share else None,
        height_class=height_class(height),
        height_m=None if height is None else round(height, 2),
        upper_type=top if top_share >= min_share else None,
        lower_type=bottom if bottom_share >= min_share else None,
    )


def _article(word: str) -> str:
    return "an" if word[:1].lower() in "aeiou" else "a"


def side_of(bearing_rad: float, others_rad: Sequence[float]) -> str | None:
    """Where a person is among others as the robot sees them, from their bearings [rad,
    counter-clockwise = left]: "on the left" / "on the right" for the outermost, "in the
    middle" for the one between two; None alone, or between more than two."""
    if not others_rad:
        return None
    left = sum(1 for b in others_rad if b > bearing_rad)  # others further left
    if left == 0:
        return "on the left"
    if left == len(others_rad):
        return "on the right"
    return "in the middle" if len(others_rad) == 2 else None


def top_phrase(desc: PersonDescription) -> str | None:
    """ "a short-sleeved red shirt" (sleeves perceived), "a red top" (not), None without a
    colour."""
    if not desc.upper_colour:
        return None
    if desc.upper_type:
        return f"{_article(desc.upper_type)} {desc.upper_type} {desc.upper_colour} shirt"
    return f"{_article(desc.upper_colour)} {desc.upper_colour} top"


def bottom_phrase(desc: PersonDescription) -> str | None:
    """ "blue shorts", "a blue skirt", "blue trousers" (also when the type was not
    perceived: the legs' region is read as trousers), None without a colour."""
    if not desc.lower_colour:
        return None
    if desc.lower_type == "skirt":
        return f"{_article(desc.lower_colour)} {desc.lower_colour} skirt"
    return f"{desc.lower_colour} {desc.lower_type or 'trousers'}"


def describe_sentence(
    desc: PersonDescription,
    *,
    name: str | None = None,
    where: str | None = None,
    side: str | None = None,
) -> str:
    """The description as one spoken sentence.

    ``name``: who it is (else "The person"); ``where``: a place phrase without the posture
    ("on the sofa", "in the kitchen"), joined to the posture when one was perceived
    ("sitting on the sofa"); ``side``: where they are among the others (:func:`side_of`):
    "Charlie is the person on the left, wearing ...". Traits not perceived are not
    mentioned; with none at all the sentence says so.
    """
    subject = name.strip() if name and name.strip() else "The person"
    if side:
        subject = (
            f"{subject} is the person {side}," if name and name.strip() else (f"The person {side}")
        )
    clothes = [c for c in (top_phrase(desc), bottom_phrase(desc)) if c]
    parts = []
    if desc.height_class in ("tall", "short"):
        parts.append(desc.height_class)
    if clothes:
        parts.append("wearing " + " and ".join(clothes))
    if desc.glasses:
        parts.append("with glasses")
    if desc.hair_colour:
        parts.append(f"with {desc.hair_colour} hair")
    if desc.posture:
        parts.append(f"{desc.posture} {where}" if where else desc.posture)
    elif where:
        parts.append(where)
    if not parts:
        who = name.strip() if name and name.strip() else "the person"
        return f"I could not make out what {who} looks like."
    if side and name and name.strip():
        return f"{subject} " + ", ".join(parts) + "."
    return f"{subject} is " + ", ".join(parts) + "."
