# A valid one-room scenario the malformed files below extend (not a shipped scenario).
name: minimal
arena:
  walls:
    - {from: [0, 0], to: [4, 0]}
    - {from: [4, 0], to: [4, 3]}
    - {from: [4, 3], to: [0, 3]}
    - {from: [0, 3], to: [0, 0]}
  rooms:
    - name: outside
      polygon: [[-3, -3], [7, -3], [7, 6], [-3, 6], [-3, -3], [0, 0], [0, 3], [4, 3], [4, 0], [0, 0]]
    - {name: room, polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]}
  doors:
    - {name: entrance, from: [0.5, 0], to: [1.4, 0], rooms: [room, outside], open: false}
    - {name: exit, from: [2.5, 0], to: [3.4, 0], rooms: [room, outside]}
  furniture:
    - name: chair
      kind: chair
      room: room
      footprint: {centre: [3, 2], size: [0.45, 0.45]}
      height_m: 0.9
      legs: true
      seats: [{id: chair, at: [3, 2], facing_rad: 0}]
  locations:
    - {name: start, pose: [0.95, -1.2, 1.5708]}
    - {name: middle, pose: [2, 1.5, 0]}
robot:
  start: [0.95, -1.2, 1.5708]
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
      - {do: open_door, door: entrance}
