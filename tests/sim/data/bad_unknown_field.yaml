# A misspelt key in a room's lighting.
extends: minimal
arena:
  rooms:
    - name: outside
      polygon: [[-3, -3], [7, -3], [7, 6], [-3, 6], [-3, -3], [0, 0], [0, 3], [4, 3], [4, 0], [0, 0]]
    - name: room
      polygon: [[0, 0], [4, 0], [4, 3], [0, 3]]
      lighting: {brightness: 1.0, colour_temp: 3000}
