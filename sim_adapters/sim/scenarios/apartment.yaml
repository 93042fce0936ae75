# A furnished apartment, 10 m x 8 m inside (wall centre lines), in an `outside` strip.
#
#   y
#   8 +-----------------+---------------------------+
#     |                 |  counter         fridge   |
#     |    bedroom  bed |                           |
#     | wardrobe        |  kitchen   table+4 chairs |
#   4.5 ......+-----+---+----------------------[door]--+
#     |       |     |  sofa (3 seats) + picture        |
#   3.5 +-[door]--+     |                                  |
#     |  hallway  |  armchair  coffee table  armchair [exit]
#     |  shoe     [door]                                   |
#     |  cabinet  |  beverage table      tv stand + TV   plant
#   0 +---[entrance]---+-----------------------------------+
#     0         3     4.5                                 10  x
#
# The `outside` room is a ring 3 m deep around the apartment (a keyhole polygon: outer
# boundary counter-clockwise, then the apartment outline clockwise). Headings: 0 = +x
# (east), 1.570796 = +y (north), -1.570796 = south, 3.141593 = west.
name: apartment
description: >-
  Apartment with hallway, living room, kitchen and bedroom; entrance door in the south wall
  of the hallway, exit door in the east wall of the living room. A host sits on the sofa;
  two guests arrive at the entrance at 20 s and 120 s and ring the bell (Receptionist).

arena:
  walls:
    # outer walls
    - {from: [0, 0], to: [10, 0]}
    - {from: [10, 0], to: [10, 8]}
    - {from: [10, 8], to: [0, 8]}
    - {from: [0, 8], to: [0, 0]}
    # interior walls
    - {from: [3, 0], to: [3, 4.5]}       # hallway | living room, bedroom | living room
    - {from: [0, 3.5], to: [3, 3.5]}     # hallway | bedroom
    - {from: [3, 4.5], to: [10, 4.5]}    # bedroom, living room | kitchen
    - {from: [4.5, 4.5], to: [4.5, 8]}   # bedroom | kitchen

  rooms:
    - name: outside
      polygon: [[-3, -3], [13, -3], [13, 11], [-3, 11], [-3, -3],
                [0, 0], [0, 8], [10, 8], [10, 0], [0, 0]]
      lighting: {brightness: 1.5, colour_temperature_k: 6500}
    - name: hallway
      polygon: [[0, 0], [3, 0], [3, 3.5], [0, 3.5]]
      lighting: {brightness: 0.8, colour_temperature_k: 3000}
    - name: living_room
      polygon: [[3, 0], [10, 0], [10, 4.5], [3, 4.5]]
      lighting: {brightness: 1.0, colour_temperature_k: 3500}
    - name: kitchen
      polygon: [[4.5, 4.5], [10, 4.5], [10, 8], [4.5, 8]]
      lighting: {brightness: 1.2, colour_temperature_k: 4500}
    - name: bedroom
      polygon: [[0, 3.5], [3, 3.5], [3, 4.5], [4.5, 4.5], [4.5, 8], [0, 8]]
      lighting: {brightness: 0.7, colour_temperature_k: 2700}

  doors:
    - {name: entrance, from: [1.05, 0], to: [2.05, 0], rooms: [hallway, outside], open: true}
    - {name: exit, from: [10, 1.5], to: [10, 2.5], rooms: [living_room, outside], open: true}
    - {name: hallway_living_room, from: [3, 1.3], to: [3, 2.2], rooms: [hallway, living_room]}
    - {name: hallway_bedroom, from: [1.0, 3.5], to: [1.9, 3.5], rooms: [hallway, bedroom]}
    - {name: living_room_kitchen, from: [8.6, 4.5], to: [9.5, 4.5], rooms: [living_room, kitchen]}

  furniture:
    # hallway
    - name: shoe_cabinet
      kind: cabinet
      room: hallway
      footprint: {centre: [0.3, 2.0], size: [0.4, 1.0]}
      height_m: 1.0
    # living room
    - name: sofa
      kind: sofa
      room: living_room
      footprint: {centre: [6.5, 3.95], size: [2.0, 0.9]}
      height_m: 0.85
      seats:
        - {id: sofa_left, at: [5.85, 3.85], facing_rad: -1.570796}
        - {id: sofa_middle, at: [6.5, 3.85], facing_rad: -1.570796}
        - {id: sofa_right, at: [7.15, 3.85], facing_rad: -1.570796}
    - name: armchair_west
      kind: armchair
      room: living_room
      footprint: {centre: [5.0, 2.3], size: [0.8, 0.8]}
      height_m: 0.9
      seats:
        - {id: armchair_west, at: [5.05, 2.3], facing_rad: 0.0}
    - name: armchair_east
      kind: armchair
      room: living_room
      footprint: {centre: [8.0, 2.3], size: [0.8, 0.8]}
      height_m: 0.9
      seats:
        - {id: armchair_east, at: [7.95, 2.3], facing_rad: 3.141593}
    - name: coffee_table
      kind: coffee_table
      room: living_room
      footprint: {centre: [6.5, 2.3], size: [1.1, 0.6]}
      height_m: 0.45
      legs: true
    - name: tv_stand
      kind: tv_stand
      room: living_room
      footprint: {centre: [6.5, 0.28], size: [1.6, 0.4]}
      height_m: 0.5
    - name: beverage_table
      kind: table
      room: living_room
      footprint: {centre: [4.0, 0.45], size: [1.0, 0.6]}
      height_m: 0.75
      legs: true
    - name: plant
      kind: plant
      room: living_room
      footprint: {centre: [9.65, 0.35], size: [0.4, 0.4]}
      height_m: 1.2
    # kitchen
    - name: counter
      kind: counter
      room: kitchen
      footprint: {centre: [7.25, 7.64], size: [3.0, 0.6]}
      height_m: 0.9
    - name: fridge
      kind: cabinet
      room: kitchen
      footprint: {centre: [9.58, 7.58], size: [0.7, 0.7]}
      height_m: 1.8
    - name: kitchen_table
      kind: table
      room: kitchen
      footprint: {centre: [6.3, 5.9], size: [1.2, 0.8]}
      height_m: 0.75
      legs: true
    - name: kitchen_chair_1
      kind: chair
      room: kitchen
      footprint: {centre: [6.0, 5.2], size: [0.45, 0.45]}
      height_m: 0.9
      legs: true
      seats: [{id: kitchen_chair_1, at: [6.0, 5.2], facing_rad: 1.570796}]
    - name: kitchen_chair_2
      kind: chair
      room: kitchen
      footprint: {centre: [6.6, 5.2], size: [0.45, 0.45]}
      height_m: 0.9
      legs: true
      seats: [{id: kitchen_chair_2, at: [6.6, 5.2], facing_rad: 1.570796}]
    - name: kitchen_chair_3
      kind: chair
      room: kitchen
      footprint: {centre: [6.0, 6.6], size: [0.45, 0.45]}
      height_m: 0.9
      legs: true
      seats: [{id: kitchen_chair_3, at: [6.0, 6.6], facing_rad: -1.570796}]
    - name: kitchen_chair_4
      kind: chair
      room: kitchen
      footprint: {centre: [6.6, 6.6], size: [0.45, 0.45]}
      height_m: 0.9
      legs: true
      seats: [{id: kitchen_chair_4, at: [6.6, 6.6], facing_rad: -1.570796}]
    # bedroom
    - name: bed
      kind: bed
      room: bedroom
      footprint: {centre: [2.0, 6.94], size: [1.6, 2.0]}
      height_m: 0.5
    - name: wardrobe
      kind: cabinet
      room: bedroom
      footprint: {centre: [0.38, 5.0], size: [0.6, 1.2]}
      height_m: 2.0

  drinks:
    - {name: water, on: beverage_table, at: [3.65, 0.45]}
    - {name: cola, on: beverage_table, at: [3.88, 0.45]}
    - {name: orange juice, on: beverage_table, at: [4.12, 0.45]}
    - {name: milk, on: beverage_table, at: [4.35, 0.45]}

  displays:
    - name: family_picture
      kind: picture
      at: [6.5, 4.44]
      facing_rad: -1.570796
      width_m: 0.9
      height_m: 0.6
      bottom_m: 1.2
      people_shown: 2
    - name: tv
      kind: tv
      at: [6.5, 0.3]
      facing_rad: 1.570796
      width_m: 1.2
      height_m: 0.7
      bottom_m: 0.55
      people_shown: 1

  locations:
    - {name: entrance, pose: [1.55, -1.2, 1.570796]}         # outside, facing the door
    - {name: hallway, pose: [1.55, 1.4, -1.570796]}          # inside, facing the entrance
    - {name: inspection_point, pose: [1.55, 1.8, 1.570796]}
    - {name: living_room, pose: [4.0, 2.6, 0.0]}             # facing the seats
    - {name: beverage_table, pose: [4.0, 1.35, -1.570796]}   # facing the drinks
    - {name: kitchen, pose: [8.3, 6.0, 3.141593]}            # facing the kitchen table
    - {name: bedroom, pose: [2.2, 4.8, 1.570796]}
    - {name: exit, pose: [11.5, 2.0, 0.0]}                   # outside, 1.5 m past the exit door
    - {name: bag_drop, pose: [8.6, 6.2, 1.570796]}          # the bag drop area (2026), kitchen

robot:
  start: [1.55, 1.4, -1.570796]   # in the hallway, facing the entrance door

speech:
  earshot_m: 4.0
  error_rate: 0.1

people:
  - id: host
    name: Charlie
    role: host
    drink: milk
    interest: football
    clothing:
      upper: {colour: navy, type: sweater}
      lower: {colour: grey, type: trousers}
      shoes_colour: brown
    height_m: 1.78
    age_range: [40, 50]
    hair_colour: grey
    glasses: true
    gender: male
    start: [6.5, 3.35, -1.570796]   # just in front of the sofa's middle seat
    script:
      - {do: sit, seat: sofa_middle}
      # 2026: asked to show the way to the bag drop area, the host leads the robot there
      - {do: lead_robot, to: bag_drop, when_asked: [drop area], speed_mps: 0.7}

  - id: guest_1
    name: Angel
    role: guest
    drink: cola
    interest: robotics
    clothing:
      upper: {colour: red, type: t-shirt}
      lower: {colour: blue, type: jeans}
      shoes_colour: white
    height_m: 1.65
    age_range: [20, 30]
    hair_colour: black
    gender: female
    start: null
    script:
      - {do: arrive, at: entrance, t_s: 20}
      - {do: ring_bell}
      - {do: wait_for_robot, near: me, within_m: 1.5}
      - {do: follow_robot, until: living_room}
      - {do: sit}

  - id: guest_2
    name: Robin
    role: guest
    drink: orange juice
    interest: cooking
    clothing:
      upper: {colour: green, type: jacket}
      lower: {colour: black, type: trousers}
      shoes_colour: black
    height_m: 1.85
    age_range: [30, 40]
    hair_colour: blond
    glasses: true
    gender: male
    start: null
    script:
      - {do: arrive, at: entrance, t_s: 120}
      - {do: ring_bell}
      - {do: wait_for_robot, near: me, within_m: 1.5}
      - {do: follow_robot, until: living_room}
      - {do: sit}
