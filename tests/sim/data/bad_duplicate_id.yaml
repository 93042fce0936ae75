# Two people with the same id.
extends: minimal
people:
  - id: anna
    name: Anna
    role: passive
    clothing:
      upper: {colour: red, type: shirt}
      lower: {colour: black, type: skirt}
      shoes_colour: black
    height_m: 1.6
    age_range: [20, 30]
    hair_colour: black
    start: [1, 1, 0]
  - id: anna
    name: Another Anna
    role: passive
    clothing:
      upper: {colour: green, type: shirt}
      lower: {colour: black, type: skirt}
      shoes_colour: black
    height_m: 1.7
    age_range: [20, 30]
    hair_colour: blond
    start: [2, 1, 0]
