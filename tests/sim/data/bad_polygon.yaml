# A room whose polygon has only two vertices.
extends: minimal
arena:
  rooms:
    - name: outside
      polygon: [[-3, -3], [7, -3], [7, 6], [-3, 6], [-3, -3], [0, 0], [0, 3], [4, 3], [4, 0], [0, 0]]
    - {name: room, polygon: [[0, 0], [4, 0]]}
