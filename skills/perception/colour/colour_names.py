"""Naming a colour (seed 000, colour detection steps 4-5): a basic name with dark / light
adjustments ("dark blue"), and the nearest finer CSS/X11 name.

The basic set is Berlin & Kay's eleven: black, white, grey, red, orange, yellow, green, blue,
purple, pink, brown. :func:`basic_name` works on hue ``h`` [deg], saturation ``s`` and value
``v`` in [0, 1] (after colour constancy):

1. achromatic by thresholds (step 5): ``v < black_v`` is black; ``s < grey_s`` is white
   (``v > white_v``), black (``v < 0.3``) or grey;
2. chromatic by hue sector, with brown for dark orange hues (``v < brown_v``) and for the
   less saturated dark reds (CSS ``brown`` is a dark, muted red), and pink for pale reds and
   magentas;
3. "dark" below ``dark_v``, "light" for pale colours (``s < light_s`` and bright); greys get
   "dark grey" / "light grey".

:func:`fine_name` is seed 000's "closest X11 colour name": the nearest entry of
:data:`CSS_COLOURS` in CIELAB (Delta E 1976).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

BASIC_COLOURS: tuple[str, ...] = (
    "black", "white", "grey", "red", "orange", "yellow", "green", "blue", "purple", "pink",
    "brown",
)  # fmt: skip

CSS_COLOURS: dict[str, tuple[int, int, int]] = {
    "black": (0, 0, 0), "dimgrey": (105, 105, 105), "grey": (128, 128, 128),
    "darkgrey": (169, 169, 169), "silver": (192, 192, 192), "white": (255, 255, 255),
    "red": (255, 0, 0), "darkred": (139, 0, 0), "maroon": (128, 0, 0), "crimson": (220, 20, 60),
    "brown": (165, 42, 42), "sienna": (160, 82, 45), "chocolate": (210, 105, 30),
    "saddlebrown": (139, 69, 19), "tan": (210, 180, 140), "beige": (245, 245, 220),
    "orange": (255, 165, 0), "darkorange": (255, 140, 0), "coral": (255, 127, 80),
    "gold": (255, 215, 0), "yellow": (255, 255, 0), "khaki": (240, 230, 140),
    "olive": (128, 128, 0), "lime": (0, 255, 0), "green": (0, 128, 0),
    "darkgreen": (0, 100, 0), "forestgreen": (34, 139, 34), "lightgreen": (144, 238, 144),
    "teal": (0, 128, 128), "cyan": (0, 255, 255), "turquoise": (64, 224, 208),
    "skyblue": (135, 206, 235), "lightblue": (173, 216, 230), "blue": (0, 0, 255),
    "royalblue": (65, 105, 225), "navy": (0, 0, 128), "purple": (128, 0, 128),
    "indigo": (75, 0, 130), "violet": (238, 130, 238), "magenta": (255, 0, 255),
    "pink": (255, 192, 203), "hotpink": (255, 105, 180),
}  # fmt: skip
"""A subset of the CSS Color Module Level 3 (X11) names with their sRGB values."""

_CSS_NAMES = tuple(CSS_COLOURS)
_CSS_LAB = cv2.cvtColor(
    np.array([list(CSS_COLOURS.values())], dtype=np.float32) / 255.0, cv2.COLOR_RGB2Lab
)[0]


@dataclass(frozen=True, slots=True)
class NamingThresholds:
    black_v: float = 0.16
    grey_s: float = 0.17
    pale_pink_s: float = 0.065
    """Reds and magentas (hue 260-20 deg) are achromatic only below this saturation: pale
    pink is the least saturated basic colour."""
    white_v: float = 0.72
    dark_v: float = 0.42
    light_s: float = 0.5
    light_v: float = 0.75
    brown_v: float = 0.6
    pink_s: float = 0.55


@dataclass(frozen=True, slots=True)
class ColourName:
    """A named colour: ``basic`` in :data:`BASIC_COLOURS`, ``modifier`` "dark" / "light" / "",
    ``fine`` the nearest CSS name, and the HSV it was named from (h [deg], s, v in [0, 1])."""

    basic: str
    modifier: str
    fine: str
    hsv: tuple[float, float, float]

    @property
    def name(self) -> str:
        """What a robot says: "dark blue", "grey", "light pink"."""
        return f"{self.modifier} {self.basic}" if self.modifier else self.basic


def _hue_name(h: float, s: float, v: float, th: NamingThresholds) -> str:
    h = h % 360.0
    if h < 15.0 or h >= 340.0 or (h >= 260.0 and s < 0.25 and v > 0.6):
        if s < th.pink_s and v > 0.6:
            return "pink"
        if s < 0.85 and v < th.brown_v + 0.1:
            return "brown"
        return "red"
    if h < 50.0:
        return "brown" if v < th.brown_v else "orange"
    if h < 72.0:
        return "brown" if v < 0.35 else "yellow"
    if h < 165.0:
        return "green"
    if h < 265.0:
        return "blue"
    if h < 320.0:
        return "pink" if s < 0.4 and v > 0.7 else "purple"
    return "pink" if s < 0.75 or v > 0.8 else "purple"


def basic_name(h: float, s: float, v: float, th: NamingThresholds | None = None) -> tuple[str, str]:
    """(basic name, modifier) of hue ``h`` [deg], saturation and value in [0, 1]."""
    th = th or NamingThresholds()
    if v < th.black_v:
        return "black", ""
    reddish = h % 360.0 >= 260.0 or h % 360.0 < 20.0
    if s < (th.pale_pink_s if reddish and v > 0.6 else th.grey_s):
        if v > th.white_v:
            return "white", ""
        if v < 0.3:
            return "black", ""
        return "grey", "dark" if v < 0.42 else ("light" if v > 0.62 else "")
    name = _hue_name(h, s, v, th)
    if name in ("brown", "pink"):
        return name, "dark" if name == "pink" and v < th.dark_v else ""
    if v < th.dark_v:
        return name, "dark"
    if s < th.light_s and v > th.light_v:
        return name, "light"
    return name, ""


def fine_name(rgb: tuple[float, float, float]) -> str:
    """The nearest :data:`CSS_COLOURS` name of an sRGB colour (0..255) in CIELAB."""
    lab = cv2.cvtColor(np.array([[rgb]], dtype=np.float32) / 255.0, cv2.COLOR_RGB2Lab)[0, 0]
    return _CSS_NAMES[int(np.argmin(np.sum((_CSS_LAB - lab) ** 2, axis=1)))]


def name_colour(h: float, s: float, v: float, th: NamingThresholds | None = None) -> ColourName:
    """The :class:`ColourName` of an HSV colour (h [deg], s and v in [0, 1])."""
    basic, modifier = basic_name(h, s, v, th)
    rgb = cv2.cvtColor(np.array([[[h, s, v]]], dtype=np.float32), cv2.COLOR_HSV2RGB)[0, 0] * 255
    return ColourName(basic, modifier, fine_name((float(rgb[0]), float(rgb[1]), float(rgb[2]))),
                      (h, s, v))  # fmt: skip
