"""The words a robot says (and the people model keeps) for a garment's perceived kind."""

from __future__ import annotations

UPPER_WORDS = {"short": "short-sleeved", "long": "long-sleeved"}
"""Sleeve length -> the adjective before the top ("a short-sleeved red shirt")."""
LOWER_WORDS = {"trousers": "trousers", "shorts": "shorts", "skirt": "skirt"}


def garment_word(kind: str | None, part: str) -> str | None:
    """The people model's ``upper_type`` / ``lower_type`` for a perceived kind (``part``
    ``"upper"`` or ``"lower"``); None for None (not perceived)."""
    if kind is None:
        return None
    table = UPPER_WORDS if part == "upper" else LOWER_WORDS
    if kind not in table:
        raise ValueError(f"unknown {part} garment kind {kind!r} (known: {', '.join(table)})")
    return table[kind]
