# Benchmark scene: the robot in the living room with five people in the camera's view
# (facing it, from behind, from the side, one pacing), for the camera_frame benchmark.
extends: apartment
name: bench_five_people
description: Five people standing in front of the robot in the living room.
robot:
  start: [3.6, 2.0, 0.0]
people:
  - id: p1
    name: Ada
    role: passive
    clothing:
      upper: {colour: red, type: t-shirt}
      lower: {colour: blue, type: trousers}
      shoes_colour: white
    height_m: 1.65
    age_range: [20, 40]
    hair_colour: black
    start: [5.8, 1.2, 3.1416]
    script: []
  - id: p2
    name: Ben
    role: passive
    clothing:
      upper: {colour: green, type: t-shirt}
      lower: {colour: black, type: trousers}
      shoes_colour: white
    height_m: 1.82
    age_range: [20, 40]
    hair_colour: brown
    start: [6.3, 3.0, -2.8]
    script: []
  - id: p3
    name: Cem
    role: passive
    clothing:
      upper: {colour: yellow, type: t-shirt}
      lower: {colour: grey, type: trousers}
      shoes_colour: white
    height_m: 1.75
    age_range: [20, 40]
    hair_colour: blond
    start: [7.0, 1.3, 0.0]
    script: []
  - id: p4
    name: Dia
    role: passive
    clothing:
      upper: {colour: purple, type: t-shirt}
      lower: {colour: blue, type: trousers}
      shoes_colour: white
    height_m: 1.6
    age_range: [20, 40]
    hair_colour: red
    start: [7.5, 3.1, 1.5708]
    script: []
  - id: p5
    name: Eli
    role: passive
    clothing:
      upper: {colour: orange, type: t-shirt}
      lower: {colour: black, type: trousers}
      shoes_colour: white
    height_m: 1.7
    age_range: [20, 40]
    hair_colour: black
    start: [8.8, 1.8, 3.1416]
    script:
      - {do: pace, amplitude_m: 0.4, period_s: 6, duration_s: 400}
