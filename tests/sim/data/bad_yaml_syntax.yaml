name: broken
arena:
  rooms:
    - name: room
      polygon: [[0, 0], [4, 0], [4, 3]
robot:
  start: [1, 1, 0]
