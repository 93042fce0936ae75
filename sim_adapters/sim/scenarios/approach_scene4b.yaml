# Seed 001, scene 4 with the robot's second start pose (north-east of the group).
extends: approach_scene4a
name: approach_scene4b
description: >-
  Scene 4 of seed 001 from the second start: the robot starts north-east of the talkers.
robot:
  start: [4.4, 5.3, 3.141593]
