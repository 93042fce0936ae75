"""The keypoint pipeline on a robot's ``CameraFrame`` (seeds 000 and 001).

See docs/perception.md.
"""
