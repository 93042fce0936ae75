# The gaze benchmark: a speaker paces left and right (1 m each way, 5 s period) 2.5 m in
# front of a standing robot for 30 s, as the 2025 rulebook's "keep looking" check asks.
extends: approach_office
name: gaze_pacing
description: A speaker paces 1 m left and right in front of the robot for 30 s.
robot:
  start: [1.0, 3.0, 0.0]
people:
  - id: speaker
    name: Robin
    role: passive
    clothing:
      upper: {colour: red, type: sweater}
      lower: {colour: blue, type: jeans}
      shoes_colour: white
    height_m: 1.72
    age_range: [25, 35]
    hair_colour: brown
    start: [3.5, 3.0, 3.141593]
    script:
      - {do: pace, amplitude_m: 1.0, period_s: 5.0, duration_s: 30.0}
