# A named location outside every room.
extends: minimal
arena:
  locations:
    - {name: start, pose: [0.95, -1.2, 1.5708]}
    - {name: far_away, pose: [50, 50, 0]}
