# Seed 001, scene 4: the target stands in a free room; two other people talk in front of
# them. Two robot start poses: this one (south-west) and approach_scene4b (north-east).
extends: approach_office
name: approach_scene4a
description: >-
  Scene 4 of seed 001: the target (Alex) in the free office, Blake and Casey talking 1.8 m
  in front of them; the robot starts south-west.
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
    start: [1.8, 3.0, 0.0]
  - id: talker_1
    name: Blake
    role: passive
    clothing:
      upper: {colour: yellow, type: sweater}
      lower: {colour: black, type: trousers}
      shoes_colour: black
    height_m: 1.72
    age_range: [25, 45]
    hair_colour: brown
    start: [3.6, 2.4, 1.570796]
  - id: talker_2
    name: Casey
    role: passive
    clothing:
      upper: {colour: purple, type: sweater}
      lower: {colour: black, type: trousers}
      shoes_colour: black
    height_m: 1.72
    age_range: [25, 45]
    hair_colour: brown
    start: [3.6, 3.6, -1.570796]
