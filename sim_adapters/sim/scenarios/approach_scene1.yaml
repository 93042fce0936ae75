# Seed 001, scene 1: the target sits behind a rectangular table (the table in front of them).
# Paper: preset A gets close even outside the target's field of view; B goes in front.
extends: approach_office
name: approach_scene1
description: >-
  Scene 1 of seed 001: the target (Alex) sits behind a rectangular table, facing the
  robot's side of it.
arena:
  furniture:
    - {name: desk, kind: table, room: office, footprint: {centre: [2.5, 3.0], size: [1.4, 0.5]},
       height_m: 0.75, legs: true}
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
