# A second house for the Receptionist, 11 m x 9 m inside (wall centre lines), in an
# `outside` strip. It differs from `apartment` on purpose: the entrance is in the WEST wall,
# the hallway is in the north-west corner, the living room is a wide room along the north
# with a two-seat sofa against its east wall plus an armchair and a dining chair, the
# kitchen is in the south-east, a study in the south-west, and the lights are dimmer and
# warmer in the living room.
#
#   y
#   9 +---------+-----------------------------[exit]-----+
#     |         |  beverage table    armchair (faces S)   |
#     | hallway |                                    sofa |
#  [entrance]  [door]          coffee table    (2 seats, |
#     | bench   |                                 faces W)|
#   5 +---------+                   chair (faces N)       |
#     |  study  +---------[door]--------------------------+ 4
#     |  desk        |                                    |
#     |  shelf       |   kitchen    table      counter    |
#   0 +--------------+------------------------------------+
#     0        2.5  5.5                                   11  x
#
# Headings: 0 = +x (east), 1.570796 = +y (north), -1.570796 = south, 3.141593 = west.
name: house_b
description: >-
  House with a north-west hallway, a wide north living room, a south-east kitchen and a
  south-west study; entrance door in the west wall of the hallway, exit door in the north
  wall of the living room. A host sits on the two-seat sofa; two guests arrive at the
  entrance at 25 s and 130 s and ring the bell (Receptionist).

arena:
  walls:
    # outer walls
    - {from: [0, 0], to: [11, 0]}
    - {from: [11, 0], to: [11, 9]}
    - {from: [11, 9], to: [0, 9]}
    - {from: [0, 9], to: [0, 0]}
    # interior walls
    - {from: [2.5, 4], to: [2.5, 9]}     # study, hallway | living room
    - {from: [0, 5], to: [2.5, 5]}       # study | hallway
    - {from: [2.5, 4], to: [11, 4]}      # study, kitchen | living room
    - {from: [5.5, 0], to: [5.5, 4]}     # study | kitchen

  rooms:
    - name: outside
      polygon: [[-3, -3], [14, -3], [14, 12], [-3, 12], [-3, -3],
                [0, 0], [0, 9], [11, 9], [11, 0], [0, 0]]
      lighting: {brightness: 1.3, colour_temperature_k: 6000}
    - name: hallway
      polygon: [[0, 5], [2.5, 5], [2.5, 9], [0, 9]]
      lighting: {brightness: 0.6, colour_temperature_k: 2700}
    - name: living_room
      polygon: [[2.5, 4], [11, 4], [11, 9], [2.5, 9]]
      lighting: {brightness: 0.7, colour_temperature_k: 2700}
    - name: kitchen
      polygon: [[5.5, 0], [11, 0], [11, 4], [5.5, 4]]
      lighting: {brightness: 1.4, colour_temperature_k: 5500}
    - name: study
      polygon: [[0, 0], [5.5, 0], [5.5, 4], [2.5, 4], [2.5, 5], [0, 5]]
      lighting: {brightness: 1.1, colour_temperature_k: 4000}

  doors:
    - {name: entrance, from: [0, 6.5], to: [0, 7.5], rooms: [hallway, outside], open: true}
    - {name: exit, from: [9, 9], to: [10, 9], rooms: [living_room, outside], open: true}
    - {name: hallway_living_room, from: [2.5, 6.6], to: [2.5, 7.5], rooms: [hallway, living_room]}
    - {name: hallway_study, from: [0.8, 5], to: [1.7, 5], rooms: [hallway, study]}
    - {name: living_room_kitchen, from: [6.2, 4], to: [7.1, 4], rooms: [living_room, kitchen]}

  furniture:
    # hallway
    - name: bench
      kind: other
      room: hallway
      footprint: {centre: [1.25, 8.7], size: [1.2, 0.4]}
      height_m: 0.45
    # living room
    - name: sofa
      kind: sofa
      room: living_room
      footprint: {centre: [10.5, 6.5], size: [1.5, 0.85], yaw_rad: 1.570796}
      height_m: 0.8
      seats:
        - {id: sofa_south, at: [10.4, 6.1], facing_rad: 3.141593}
        - {id: sofa_north, at: [10.4, 6.9], facing_rad: 3.141593}
    - name: armchair
      kind: armchair
      room: living_room
      footprint: {centre: [8.6, 8.4], size: [0.8, 0.8]}
      height_m: 0.9
      seats:
        - {id: armchair, at: [8.6, 8.35], facing_rad: -1.570796}
    - name: dining_chair
      kind: chair
      room: living_room
      footprint: {centre: [8.6, 4.6], size: [0.45, 0.45]}
      height_m: 0.9
      legs: true
      seats: [{id: dining_chair, at: [8.6, 4.6], facing_rad: 1.570796}]
    - name: coffee_table
      kind: coffee_table
      room: living_room
      footprint: {centre: [9.0, 6.5], size: [1.0, 0.6], yaw_rad: 1.570796}
      height_m: 0.4
      legs: true
    - name: beverage_table
      kind: table
      room: living_room
      footprint: {centre: [4.5, 8.6], size: [1.0, 0.5]}
      height_m: 0.75
      legs: true
    - name: floor_lamp
      kind: other
      room: living_room
      footprint: {centre: [10.7, 4.3], size: [0.3, 0.3]}
      height_m: 1.6
    # kitchen
    - name: counter
      kind: counter
      room: kitchen
      footprint: {centre: [10.7, 2.0], size: [0.6, 3.0]}
      height_m: 0.9
    - name: kitchen_table
      kind: table
      room: kitchen
      footprint: {centre: [8.0, 1.8], size: [1.2, 0.8]}
      height_m: 0.75
      legs: true
    - name: kitchen_chair_1
      kind: chair
      room: kitchen
      footprint: {centre: [8.0, 0.95], size: [0.45, 0.45]}
      height_m: 0.9
      legs: true
      seats: [{id: kitchen_chair_1, at: [8.0, 0.95], facing_rad: 1.570796}]
    - name: kitchen_chair_2
      kind: chair
      room: kitchen
      footprint: {centre: [8.0, 2.65], size: [0.45, 0.45]}
      height_m: 0.9
      legs: true
      seats: [{id: kitchen_chair_2, at: [8.0, 2.65], facing_rad: -1.570796}]
    # study
    - name: desk
      kind: table
      room: study
      footprint: {centre: [1.0, 1.5], size: [1.4, 0.7]}
      height_m: 0.75
      legs: true
    - name: bookshelf
      kind: shelf
      room: study
      footprint: {centre: [4.0, 0.25], size: [2.0, 0.4]}
      height_m: 1.9

  drinks:
    - {name: water, on: beverage_table, at: [4.15, 8.6]}
    - {name: cola, on: beverage_table, at: [4.38, 8.6]}
    - {name: orange juice, on: beverage_table, at: [4.62, 8.6]}
    - {name: milk, on: beverage_table, at: [4.85, 8.6]}

  displays:
    - name: poster
      kind: picture
      at: [2.56, 6.0]
      facing_rad: 0.0
      width_m: 0.6
      height_m: 0.8
      bottom_m: 1.1
      people_shown: 1

  locations:
    - {name: entrance, pose: [-1.2, 7.0, 0.0]}               # outside, facing the door
    - {name: hallway, pose: [1.3, 7.0, 3.141593]}            # inside, facing the entrance
    - {name: inspection_point, pose: [1.6, 7.0, 0.0]}
    - {name: living_room, pose: [6.5, 6.5, 0.0]}             # facing the seats
    - {name: beverage_table, pose: [4.5, 7.5, 1.570796]}     # facing the drinks
    - {name: kitchen, pose: [6.5, 1.8, 0.0]}                 # facing the kitchen table
    - {name: study, pose: [3.5, 2.5, 3.141593]}
    - {name: exit, pose: [9.5, 10.5, 1.570796]}              # outside, 1.5 m past the exit door
    - {name: bag_drop, pose: [1.3, 7.9, 1.570796]}           # the bag drop area (2026), by the bench

robot:
  start: [1.3, 7.0, 3.141593]   # in the hallway, facing the entrance door

trial:
  # What the team is told before the test: the host (randomised trials announce the drawn one).
  params: {host_name: Jordan, host_drink: water, host_interest: football}

speech:
  earshot_m: 4.0
  error_rate: 0.1

people:
  - id: host
    name: Jordan
    role: host
    drink: water
    interest: football
    clothing:
      upper: {colour: white, type: shirt}
      lower: {colour: black, type: trousers}
      shoes_colour: black
    height_m: 1.70
    age_range: [50, 60]
    hair_colour: brown
    gender: female
    start: [9.9, 6.9, 3.141593]   # just in front of the sofa's north seat
    script:
      - {do: sit, seat: sofa_north}
      # 2026: asked to show the way to the bag drop area, the host leads the robot there
      - {do: lead_robot, to: bag_drop, when_asked: [drop area], speed_mps: 0.7}

  - id: guest_1
    name: Morgan
    role: guest
    drink: milk
    interest: music
    clothing:
      upper: {colour: yellow, type: hoodie}
      lower: {colour: grey, type: shorts}
      shoes_colour: red
    height_m: 1.92
    age_range: [18, 25]
    hair_colour: red
    gender: male
    start: null
    script:
      - {do: arrive, at: entrance, t_s: 25}
      - {do: ring_bell}
      - {do: wait_for_robot, near: me, within_m: 1.5}
      - {do: follow_robot, until: living_room}
      - {do: sit}

  - id: guest_2
    name: Paris
    role: guest
    drink: cola
    interest: hiking
    clothing:
      upper: {colour: purple, type: sweater}
      lower: {colour: blue, type: jeans}
      shoes_colour: white
    height_m: 1.58
    age_range: [60, 70]
    hair_colour: white
    glasses: true
    gender: female
    start: null
    script:
      - {do: arrive, at: entrance, t_s: 130}
      - {do: ring_bell}
      - {do: wait_for_robot, near: me, within_m: 1.5}
      - {do: follow_robot, until: living_room}
      - {do: sit}
