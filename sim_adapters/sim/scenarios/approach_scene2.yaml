# Seed 001, scene 2: the target sits in the inner corner of an L-shaped table: the goals
# left are fewer than in scene 1.
extends: approach_office
name: approach_scene2
description: >-
  Scene 2 of seed 001: the target (Alex) sits behind an L-shaped table (one leg in front,
  one to their left).
arena:
  furniture:
    - {name: desk_front, kind: table, room: office,
       footprint: {centre: [2.5, 3.0], size: [1.4, 0.5]}, height_m: 0.75, legs: true}
    - {name: desk_side, kind: table, room: office,
       footprint: {centre: [3.5, 3.5], size: [0.6, 1.5]}, height_m: 0.75, legs: true}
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
    start: [2.5, 3.55, -1.570796]
