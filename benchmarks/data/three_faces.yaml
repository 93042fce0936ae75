# Face close-up scene: the robot in the living room with three people 1.3-1.9 m ahead facing
# it (different skin, hair and glasses), for the camera's face pictures in docs/simulator.md.
extends: apartment
name: three_faces
description: Three people facing the robot at 1.3 to 1.9 m in the living room.
robot:
  start: [3.6, 2.0, 0.0]
people:
  - id: f1
    name: Ada
    role: passive
    clothing:
      upper: {colour: red, type: sweater}
      lower: {colour: blue, type: jeans}
      shoes_colour: white
    height_m: 1.65
    age_range: [20, 40]
    hair_colour: black
    skin_colour: brown
    start: [5.45, 2.5, 3.4]   # beside the west armchair (its footprint ends at x = 5.4)
    script: []
  - id: f2
    name: Ben
    role: passive
    clothing:
      upper: {colour: navy, type: jacket}
      lower: {colour: grey, type: trousers}
      shoes_colour: black
    height_m: 1.80
    age_range: [40, 60]
    hair_colour: blond
    skin_colour: light
    glasses: true
    start: [5.5, 1.95, 3.1416]
    script: []
  - id: f3
    name: Cem
    role: passive
    clothing:
      upper: {colour: white, type: shirt}
      lower: {colour: black, type: trousers}
      shoes_colour: brown
    height_m: 1.72
    age_range: [20, 40]
    hair_colour: brown
    skin_colour: medium
    start: [5.2, 1.35, 2.9]
    script: []
