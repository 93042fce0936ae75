# Seed 001, scene 3: the target faces the wall, sitting at a table against it; the room
# beyond the wall is close enough to hold goals "in front" of them.
# Paper: preset B may set its goal in the other room; preset C does not.
extends: approach_office
name: approach_scene3
description: >-
  Scene 3 of seed 001: the target (Alex) sits at a table against the office's east wall,
  facing the wall; next_room lies beyond it.
arena:
  furniture:
    - {name: wall_desk, kind: table, room: office,
       footprint: {centre: [4.72, 3.6], size: [0.44, 1.2]}, height_m: 0.75, legs: true}
people:
  - id: target
    name: Alex
    role: passive
    clothing:
      upper: {colour: green, type: sweater}
      lower: {colour: black, type: trousers}
      shoes_colour: black
    height_m: 1.72
    age_range: [25, 45]
    hair_colour: brown
    start: [4.25, 3.6, 0.0]
