# Two-room office for the social-approach scenes of seed 001 (its Figure 6). The scenes
# (approach_scene1..4b) extend it with furniture, people and the robot's start.
#
#   y
#   6 +------------------------+-----------+
#     |                        |           |
#     |        office          | next_room |
#     |                        |           |
#     |                        |           |
#   1.5                     [door]         |
#   0.6                        |           |
#   0 +------------------------+-----------+
#     0                        5           8  x
name: approach_office
description: >-
  An empty two-room office (office 5 m x 6 m, next_room 3 m x 6 m, one door between them);
  the base of the approach scenes.

arena:
  walls:
    - {from: [0, 0], to: [8, 0]}
    - {from: [8, 0], to: [8, 6]}
    - {from: [8, 6], to: [0, 6]}
    - {from: [0, 6], to: [0, 0]}
    - {from: [5, 0], to: [5, 6]}
  rooms:
    - name: office
      polygon: [[0, 0], [5, 0], [5, 6], [0, 6]]
    - name: next_room
      polygon: [[5, 0], [8, 0], [8, 6], [5, 6]]
  doors:
    - {name: office_door, from: [5, 0.6], to: [5, 1.5], rooms: [office, next_room]}
  locations:
    - {name: office_entry, pose: [0.8, 1.0, 0.0]}
    - {name: next_room_centre, pose: [6.5, 3.0, 3.141593]}

robot:
  start: [0.8, 1.0, 0.0]
