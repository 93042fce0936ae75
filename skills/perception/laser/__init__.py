"""Leg detection on 2D laser scans: segmentation, features, boosted trees."""
