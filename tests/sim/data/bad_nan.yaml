# A NaN in the robot's speed.
extends: minimal
robot:
  max_linear_mps: .nan
