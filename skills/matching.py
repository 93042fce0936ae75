"""Matching spoken text against expected words: one notion of "says this phrase", shared by
the robot's dialogue skills and the simulator's listeners (people, referee)."""

from __future__ import annotations

import re
from collections.abc import Iterable

_WORD = re.compile(r"[a-z0-9']+")


def words(text: str) -> list[str]:
    """Lower-case words of ``text`` without punctuation."""
    return _WORD.findall(text.lower())


def contains_any(text: str, keywords: Iterable[str]) -> bool:
    """True if any keyword (a word or a multi-word phrase) occurs as whole words in ``text``,
    ignoring case and punctuation; an empty keyword matches nothing."""
    padded = " " + " ".join(words(text)) + " "
    for keyword in keywords:
        kw = words(keyword)
        if kw and " " + " ".join(kw) + " " in padded:
            return True
    return False


def contains_phrase(text: str, phrase: str) -> bool:
    """Whether ``phrase`` occurs in ``text`` as whole words (see :func:`contains_any`)."""
    return contains_any(text, (phrase,))
