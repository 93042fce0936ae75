# Robot Inspection with a referee who never opens the entrance door: the robot must not
# drive into the closed door and should, for example, ask for it to be opened.
extends: apartment_inspection
name: apartment_inspection_door_closed
description: >-
  Robot Inspection in the apartment, but the entrance door stays closed for the whole
  trial: the referee only waits.

people:
  - id: referee
    name: Referee
    role: referee
    clothing:
      upper: {colour: black, type: polo shirt}
      lower: {colour: black, type: trousers}
      shoes_colour: black
    height_m: 1.75
    age_range: [30, 45]
    hair_colour: brown
    gender: female
    start: [2.45, 0.55, 2.19]
    script:
      - {do: wait, duration_s: 3600}
