"""Clothing colour: regions from keypoints or boxes, colour constancy, colour names (seed 000)."""
