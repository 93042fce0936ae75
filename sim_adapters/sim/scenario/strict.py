"""Strict scalar types for scenario fields: no coercion between YAML kinds.

``height_m: true`` is not 1.0, ``height_m: "1.8"`` is not 1.8, ``open: "yes"`` is not true and
``people_shown: 2.0`` is not 2: a number must be written as a number and a boolean as ``true``
or ``false``. An integer is accepted where a float is expected.
"""

from __future__ import annotations

from typing import Annotated

from pydantic import Strict

Float = Annotated[float, Strict()]
"""A number (an integer is fine); not a boolean or a string."""
Int = Annotated[int, Strict()]
"""A whole number; not a boolean, a float or a string."""
Bool = Annotated[bool, Strict()]
"""``true`` or ``false`` only."""

__all__ = ["Bool", "Float", "Int"]
