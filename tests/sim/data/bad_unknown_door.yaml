# The referee's script opens a door that does not exist.
extends: minimal
people:
  - id: referee
    name: Referee
    role: referee
    clothing:
      upper: {colour: blue, type: shirt}
      lower: {colour: black, type: trousers}
      shoes_colour: black
    height_m: 1.8
    age_range: [30, 40]
    hair_colour: brown
    start: [1.5, 1, 3.14]
    script:
      - {do: wait, duration_s: 3}
      - {do: wait, duration_s: 1}
      - {do: open_door, door: frontdoor}
