"""Body proportions and walking-aid dimensions of the simulated people (see
:mod:`sim_adapters.sim.body`)."""

from __future__ import annotations

RGB = tuple[int, int, int]

# --------------------------------------------------------------------------- proportions

HIP_Z = 0.530
"""Hip joint height / body height (Drillis & Contini)."""
KNEE_Z = 0.285
ANKLE_Z = 0.039
SHOULDER_Z = 0.818
ELBOW_Z = 0.630
WRIST_Z = 0.485
EYE_Z = 0.936
FOOT_LEN = 0.152
HAND_LEN = 0.108
HEAD_RADIUS = 0.052
"""Head sphere radius / body height (top of the sphere at the top of the head)."""
NECK_RADIUS = 0.03
UPPER_ARM_RADIUS = 0.026
FOREARM_RADIUS = 0.021
HAND_RADIUS = 0.022
SHOE_RADIUS = 0.025
"""Segment radii / body height."""
TORSO_RADIUS = 0.2
"""Radius of each of the two torso capsules (and the pelvis) / shoulder width."""
SHOULDER_WIDTH = 0.25
"""Default shoulder (biacromial) width / body height."""
HIP_HALF = 0.2
"""Half the distance between the hip joints / shoulder width."""
LEG_RADIUS_M = 0.06
"""Default shin radius [m]; thighs are :data:`THIGH_SCALE` times thicker."""
THIGH_SCALE = 1.3
LONG_SKIRT_EXTRA_M = 0.04
"""A long skirt's hem reaches this far beyond a leg's own outline [m]."""
WALK_FOOT_HALF_M = 0.025
"""Half the lateral distance between the ankles at full stride (feet near the line of walk)."""
SWING_LIFT_M = 0.04
"""How high the swinging foot lifts at mid-swing, at full stride [m]."""
SEAT_HEIGHT_M = 0.45
"""Hip height of a person sitting on a seat [m]."""
WHEELCHAIR_SEAT_M = 0.48
WHEELCHAIR_KNEE_RISE_M = 0.05
WHEELCHAIR_SHIN_FORWARD_M = 0.10
LYING_LIFT_M = 0.10
"""Height of a lying person's body axis above what they lie on [m]."""
WAVE_HZ = 2.0
WAVE_AMPLITUDE_RAD = 0.5
STEP_LENGTH = 0.4
"""Step length at normal walking speed / body height."""
NORMAL_SPEED_MPS = 1.2

CRUTCH_RADIUS_M = 0.0125
WALKER_WIDTH_M = 0.60
WALKER_DEPTH_M = 0.50
WALKER_TUBE_M = 0.0125
WALKER_BRACE_Z_M = 0.30
WHEELCHAIR_WIDTH_M = 0.65
WHEELCHAIR_LENGTH_M = 1.00
REAR_WHEEL_R_M = 0.30
CASTER_R_M = 0.06
TYRE_HALF_M = 0.015
FRAME_TUBE_M = 0.012

AID_RGB: dict[str, RGB] = {
    "crutch": (175, 175, 185),
    "walker": (185, 185, 195),
    "wheelchair": (55, 55, 60),
    "tyre": (20, 20, 20),
}
