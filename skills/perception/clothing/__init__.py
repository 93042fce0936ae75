"""Clothing type from the keypoint regions: sleeve length and bottom type (trousers, shorts,
skirt), each ``unknown`` when the regions are hidden, too small or the colours do not tell."""
