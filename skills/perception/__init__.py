"""Per-frame people perception on plain numpy arrays (no py_trees, no simulator).

One concept per module: candidate filtering (:mod:`.candidates`, seed 001), 3D body parts
and the flat-"person" test (:mod:`.body3d`, :mod:`.flat_filter`, seed 001), orientation
(:mod:`.orientation`, seeds 000 and 001), position from the 2D image alone
(:mod:`.position2d`, seed 000), body and hand posture (:mod:`.posture`,
:mod:`.hand_posture`, seed 000), clothing colour (:mod:`.clothing_regions`,
:mod:`.colour_constancy`, :mod:`.colour_names`, :mod:`.clothing_colour`, seed 000), and the
per-frame pipeline that joins them into one :class:`~skills.perception.percept.PersonPercept`
per person (:mod:`.percept`). See docs/perception.md.
"""
