"""Matching recognised speech against expected words."""

from __future__ import annotations

import re
from collections.abc import Iterable

_WORD = re.compile(r"[a-z0-9']+")


def words(text: str) -> list[str]:
    """Lower-case words of ``text`` without punctuation."""
    return _WORD.findall(text.lower())


def contains_any(text: str, keywords: Iterable[str]) -> bool:
    """True if any keyword (a word or a multi-word phrase) occurs as whole words in ``text``."""
    padded = " " + " ".join(words(text)) + " "
    return any(" " + " ".join(words(k)) + " " in padded for k in keywords)
