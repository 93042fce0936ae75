"""The colour names a scenario may use, with their sRGB values (CSS/X11 definitions)."""

from __future__ import annotations

from sim_adapters.sim.scenario.strict import short

COLOURS: dict[str, tuple[int, int, int]] = {
    "black": (0, 0, 0),
    "white": (255, 255, 255),
    "grey": (128, 128, 128),
    "gray": (128, 128, 128),
    "darkgrey": (169, 169, 169),
    "silver": (192, 192, 192),
    "red": (255, 0, 0),
    "darkred": (139, 0, 0),
    "maroon": (128, 0, 0),
    "orange": (255, 165, 0),
    "yellow": (255, 255, 0),
    "gold": (255, 215, 0),
    "olive": (128, 128, 0),
    "green": (0, 128, 0),
    "darkgreen": (0, 100, 0),
    "lime": (0, 255, 0),
    "teal": (0, 128, 128),
    "cyan": (0, 255, 255),
    "turquoise": (64, 224, 208),
    "blue": (0, 0, 255),
    "navy": (0, 0, 128),
    "lightblue": (173, 216, 230),
    "skyblue": (135, 206, 235),
    "purple": (128, 0, 128),
    "violet": (238, 130, 238),
    "magenta": (255, 0, 255),
    "pink": (255, 192, 203),
    "brown": (165, 42, 42),
    "beige": (245, 245, 220),
    "khaki": (240, 230, 140),
    "tan": (210, 180, 140),
}
"""Clothing colours: lower-case CSS/X11 names -> (r, g, b) in 0..255."""

HAIR_COLOURS: dict[str, tuple[int, int, int]] = {
    "black": (25, 20, 20),
    "brown": (100, 65, 35),
    "blond": (225, 195, 120),
    "red": (170, 65, 30),
    "auburn": (120, 45, 30),
    "grey": (150, 150, 150),
    "gray": (150, 150, 150),
    "white": (235, 235, 230),
    "bald": (225, 190, 160),
}
"""Hair colours -> (r, g, b); ``bald`` is skin-coloured."""

SKIN_COLOURS: dict[str, tuple[int, int, int]] = {
    "pale": (255, 224, 204),
    "light": (241, 194, 167),
    "medium": (216, 163, 124),
    "olive": (190, 140, 95),
    "brown": (141, 85, 54),
    "dark": (92, 58, 40),
}
"""Skin tones a person may have -> (r, g, b) (for rendering; not a described trait)."""


def check_colour(name: str, table: dict[str, tuple[int, int, int]] = COLOURS) -> str:
    """``name`` lower-cased if it is in ``table``; else ValueError listing the known names."""
    key = name.strip().lower()
    if key not in table:
        raise ValueError(f"unknown colour {short(name)} (known: {', '.join(table)})")
    return key
