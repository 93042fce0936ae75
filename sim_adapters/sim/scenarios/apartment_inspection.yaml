# Robot Inspection / Poster Session start: the robot waits outside the closed entrance door,
# the referee opens it, the robot drives to the inspection point, introduces itself, waits
# for the inspection and leaves through the (open) exit door.
#
# `extends: apartment` takes everything from apartment.yaml (beside this file) and deep-merges this
# file onto it: mappings merge key by key, lists (doors, people) are replaced as a whole.
extends: apartment
name: apartment_inspection
description: >-
  Robot Inspection in the apartment: entrance door closed until the referee opens it at
  3 s; the robot goes to the inspection point in the hallway, says its name, is inspected
  for 5 s, and is asked to leave through the exit in the east wall of the living room.

arena:
  doors:
    - {name: entrance, from: [1.05, 0], to: [2.05, 0], rooms: [hallway, outside], open: false}
    - {name: exit, from: [10, 1.5], to: [10, 2.5], rooms: [living_room, outside], open: true}
    - {name: hallway_living_room, from: [3, 1.3], to: [3, 2.2], rooms: [hallway, living_room]}
    - {name: hallway_bedroom, from: [1.0, 3.5], to: [1.9, 3.5], rooms: [hallway, bedroom]}
    - {name: living_room_kitchen, from: [8.6, 4.5], to: [9.5, 4.5], rooms: [living_room, kitchen]}

robot:
  start: [1.55, -1.2, 1.570796]   # the `entrance` location: outside, facing the closed door

speech:
  error_rate: 0.1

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
    # In the hallway beside the entrance door (within reach of it), 1.5 m from the
    # inspection point, facing it.
    start: [2.45, 0.55, 2.19]
    script:
      - {do: wait, duration_s: 3}
      - {do: open_door, door: entrance}
      - {do: wait_for_robot, near: inspection_point, within_m: 0.6, still_for_s: 1}
      - {do: wait_for_robot_to_say, any_of: [name, am, hello]}
      - {do: wait, duration_s: 5}   # the inspection
      - do: say
        text: Thank you, the inspection is done. Please continue and leave through the exit.
        repeat_every_s: 8
        max_times: 4
