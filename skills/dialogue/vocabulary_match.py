"""Matching a misheard answer against a closed vocabulary (names, drinks, interests).

The recogniser swaps words for similar ones ("Robyn" for "Robin", "cook" for "coke") and drops
words. An answer is compared with every vocabulary entry over every window of its words of the
entry's length, with rapidfuzz's normalised Indel similarity (0-100); the best entry wins (the
longer one when two are as similar, so "red wine" beats the "wine" inside it, which is then no
runner-up either). How
sure the robot is combines that similarity with the recogniser's confidence:
``certainty = confidence * similarity / 100``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

from rapidfuzz import fuzz

from skills.matching import words

MIN_SIMILARITY = 75.0
"""Below this similarity [0-100] an answer names no vocabulary entry."""


@dataclass(frozen=True, slots=True)
class VocabularyMatch:
    """The vocabulary entry an answer names, how similar it sounded and how sure we are."""

    value: str
    similarity: float
    certainty: float
    runner_up: float
    """Similarity of the best *other* entry (an ambiguous answer has two close ones)."""


def best_match(
    text: str, vocabulary: Sequence[str], confidence: float, min_similarity: float = MIN_SIMILARITY
) -> VocabularyMatch | None:
    """The vocabulary entry ``text`` names, or ``None`` when none is similar enough."""
    said = words(text)
    if not said or not vocabulary:
        return None
    scores: list[tuple[float, int, str]] = []
    for entry in vocabulary:
        target = " ".join(words(entry))
        n = max(1, len(target.split()))
        best = 0.0
        for i in range(max(1, len(said) - n + 1)):
            window = " ".join(said[i : i + n])
            best = max(best, fuzz.ratio(window, target))
        scores.append((best, n, entry))
    # equally similar: the longer entry ("red wine" over the "wine" inside it)
    scores.sort(key=lambda s: (-s[0], -s[1]))
    sim, _, value = scores[0]
    if sim < min_similarity:
        return None
    inside = set(words(value))
    others = [score for score, _, entry in scores[1:] if not set(words(entry)) <= inside]
    runner_up = others[0] if others else 0.0
    return VocabularyMatch(value, sim, max(0.0, min(1.0, confidence)) * sim / 100.0, runner_up)
