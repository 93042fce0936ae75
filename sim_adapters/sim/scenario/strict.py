"""Strict scalar types for scenario fields (no coercion between YAML kinds), and the bounded
``repr`` every scenario message uses for a value from the file.

``height_m: true`` is not 1.0, ``height_m: "1.8"`` is not 1.8, ``open: "yes"`` is not true and
``people_shown: 2.0`` is not 2: a number must be written as a number and a boolean as ``true``
or ``false``. An integer is accepted where a float is expected.
"""

from __future__ import annotations

import reprlib
from typing import Annotated, Any

from pydantic import Strict

Float = Annotated[float, Strict()]
"""A number (an integer is fine); not a boolean or a string."""
Int = Annotated[int, Strict()]
"""A whole number; not a boolean, a float or a string."""
Bool = Annotated[bool, Strict()]
"""``true`` or ``false`` only."""


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxdict, _REPR.maxlist, _REPR.maxtuple = 2, 4, 4, 4
_REPR.maxstring = _REPR.maxother = 60


def short(value: Any, limit: int = 60) -> str:
    """A bounded ``repr`` (at most ``limit`` characters, however large or deep ``value``)."""
    text = _REPR.repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


__all__ = ["Bool", "Float", "Int", "short"]
