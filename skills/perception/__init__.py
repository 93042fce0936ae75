"""Per-frame people perception on plain numpy arrays (no py_trees, no simulator).

One sub-package per role, one concept per module:

- :mod:`.camera`: the keypoint pipeline on a ``CameraFrame``: candidate filtering
  (:mod:`.camera.candidates`, seed 001), 3D body parts and the flat-"person" test
  (:mod:`.camera.body3d`, :mod:`.camera.flat_filter`, seed 001), orientation
  (:mod:`.camera.orientation`, seeds 000 and 001), position from the 2D image alone
  (:mod:`.camera.position2d`, seed 000), body and hand posture (:mod:`.camera.posture`,
  :mod:`.camera.hand_posture`, seed 000), and the per-frame pipeline that joins them into one
  :class:`~skills.perception.camera.percept.PersonPercept` per person (:mod:`.camera.percept`).
- :mod:`.colour`: clothing colour (regions, colour constancy, colour names, seed 000).
- :mod:`.photo`: people, faces and clothing in real photographs (``athome describe``).
- :mod:`.laser`: leg detection on laser scans (segments, features, boosted trees).
- :mod:`.data`: the shipped calibration table and leg models.

See docs/perception.md.
"""
