"""People's bodies: a skeleton from height, posture, arm pose and gait, as points and capsules.

The simulator's sensors see people only through this module: the laser cuts legs and walking
aids with a horizontal plane (:func:`leg_sections`, :func:`aid_sections`, :func:`laser_scene`),
the camera renders :func:`body_capsules` and projects :func:`keypoints_3d`. Everything is in
the map frame [m]; ``z`` is height above the floor.

Proportions are Drillis & Contini's segment ratios of body height ``H`` (hip joint 0.530 H,
knee 0.285 H, ankle 0.039 H, shoulder 0.818 H, elbow 0.630 H, wrist 0.485 H, eye 0.936 H,
foot length 0.152 H); shoulder width defaults to 0.25 H and the hip joints sit 0.4 shoulder
widths apart. "Right" is always the person's own right: facing ``+x``, it is at lower ``y``.

Gait: the ankles move fore and aft in antiphase, ``+-stride_m * sin(gait_phase_rad)`` (right
foot forward for ``sin > 0``); the knees follow by two-link inverse kinematics, bending
forward as the pelvis drops at double support and the swinging foot lifts. While walking the
feet close in toward the line of progression, so at mid-stance (``sin = 0``) the two shins
overlap in a laser at 30 cm (one merged blob), and at the extremes they are far apart.
Standing people sway as an inverted pendulum about the ankles (``sway_m`` is the shoulder
offset). Wheelchair users are always seated in their wheelchair.

Additions to the agreed API (additive: defaulted fields and new functions, so callers of
the agreed API keep working): ``BodyState.gait_dir_rad`` (side-steps while pacing) and
``BodyState.support_m`` (seat or bed height); :func:`body_sections` (the whole body cut at any
height; :func:`laser_scene` uses it, so a scanner mounted at chest height sees torsos) and
:func:`effective_posture`.

The package, by role: :mod:`.model` (what a body is: parameters, state, capsules, plane
sections), :mod:`.proportions` (body ratios and walking-aid sizes), :mod:`.skeleton` (joints
from posture, arms, gait and sway), :mod:`.aids` (walking aids' tubes and wheels),
:mod:`.capsules` (the body as the camera renders it) and :mod:`.sections` (the body as a
laser's plane cuts it).
"""

from sim_adapters.sim.body.capsules import (
    CapsuleArrays,
    body_capsules,
    capsule_arrays_and_keypoints,
    capsules_and_keypoints,
)
from sim_adapters.sim.body.model import (
    Aid,
    ArmPose,
    Body,
    BodyParams,
    BodyState,
    Capsule,
    LaserScene,
    Posture,
    body_params,
    effective_posture,
)
from sim_adapters.sim.body.proportions import (
    AID_RGB,
    ANKLE_Z,
    CASTER_R_M,
    CRUTCH_RADIUS_M,
    ELBOW_Z,
    EYE_Z,
    FOOT_LEN,
    FOREARM_RADIUS,
    FRAME_TUBE_M,
    HAND_LEN,
    HAND_RADIUS,
    HEAD_RADIUS,
    HIP_HALF,
    HIP_Z,
    KNEE_Z,
    LEG_RADIUS_M,
    LONG_SKIRT_EXTRA_M,
    LYING_LIFT_M,
    NECK_RADIUS,
    NORMAL_SPEED_MPS,
    REAR_WHEEL_R_M,
    SEAT_HEIGHT_M,
    SHOE_RADIUS,
    SHOULDER_WIDTH,
    SHOULDER_Z,
    STEP_LENGTH,
    SWING_LIFT_M,
    THIGH_SCALE,
    TORSO_RADIUS,
    TYRE_HALF_M,
    UPPER_ARM_RADIUS,
    WALK_FOOT_HALF_M,
    WALKER_BRACE_Z_M,
    WALKER_DEPTH_M,
    WALKER_TUBE_M,
    WALKER_WIDTH_M,
    WAVE_AMPLITUDE_RAD,
    WAVE_HZ,
    WHEELCHAIR_KNEE_RISE_M,
    WHEELCHAIR_LENGTH_M,
    WHEELCHAIR_SEAT_M,
    WHEELCHAIR_SHIN_FORWARD_M,
    WHEELCHAIR_WIDTH_M,
    WRIST_Z,
)
from sim_adapters.sim.body.sections import aid_sections, body_sections, laser_scene, leg_sections
from sim_adapters.sim.body.skeleton import body_leg_shape, keypoints_3d

__all__ = [
    "AID_RGB",
    "ANKLE_Z",
    "Aid",
    "ArmPose",
    "Body",
    "BodyParams",
    "BodyState",
    "CASTER_R_M",
    "CRUTCH_RADIUS_M",
    "Capsule",
    "CapsuleArrays",
    "ELBOW_Z",
    "EYE_Z",
    "FOOT_LEN",
    "FOREARM_RADIUS",
    "FRAME_TUBE_M",
    "HAND_LEN",
    "HAND_RADIUS",
    "HEAD_RADIUS",
    "HIP_HALF",
    "HIP_Z",
    "KNEE_Z",
    "LEG_RADIUS_M",
    "LONG_SKIRT_EXTRA_M",
    "LYING_LIFT_M",
    "LaserScene",
    "NECK_RADIUS",
    "NORMAL_SPEED_MPS",
    "Posture",
    "REAR_WHEEL_R_M",
    "SEAT_HEIGHT_M",
    "SHOE_RADIUS",
    "SHOULDER_WIDTH",
    "SHOULDER_Z",
    "STEP_LENGTH",
    "SWING_LIFT_M",
    "THIGH_SCALE",
    "TORSO_RADIUS",
    "TYRE_HALF_M",
    "UPPER_ARM_RADIUS",
    "WALKER_BRACE_Z_M",
    "WALKER_DEPTH_M",
    "WALKER_TUBE_M",
    "WALKER_WIDTH_M",
    "WALK_FOOT_HALF_M",
    "WAVE_AMPLITUDE_RAD",
    "WAVE_HZ",
    "WHEELCHAIR_KNEE_RISE_M",
    "WHEELCHAIR_LENGTH_M",
    "WHEELCHAIR_SEAT_M",
    "WHEELCHAIR_SHIN_FORWARD_M",
    "WHEELCHAIR_WIDTH_M",
    "WRIST_Z",
    "aid_sections",
    "body_capsules",
    "body_leg_shape",
    "body_params",
    "body_sections",
    "capsule_arrays_and_keypoints",
    "capsules_and_keypoints",
    "effective_posture",
    "keypoints_3d",
    "laser_scene",
    "leg_sections",
]
