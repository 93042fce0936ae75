# A visitor arrives at the entrance at 5 s, rings the bell, steps into the hallway and says
# hello; once the robot has told the time, they say goodbye and leave. Everything else is
# athome's shipped apartment (its people are replaced by the visitor).
extends: apartment
name: greeter_doorbell
description: >-
  A visitor rings at the entrance of the apartment, steps into the hallway, where the robot
  waits, and says hello.

trial:
  params:
    robot_name: Athome
    clock_at_start: "18:30"

people:
  - id: visitor
    name: Sam
    drink: tea
    interest: gardening
    role: guest
    clothing:
      upper: {colour: yellow, type: raincoat}
      lower: {colour: blue, type: jeans}
      shoes_colour: black
    height_m: 1.7
    age_range: [25, 35]
    hair_colour: brown
    start: null
    script:
      - {do: arrive, at: entrance, t_s: 5}
      - {do: ring_bell}
      - {do: go_to, target: [1.55, 0.45]}
      - {do: say, text: "Hello? Is anybody home?", repeat_every_s: 7, max_times: 3}
      - {do: wait_for_robot_to_say, any_of: [time]}
      - {do: say, text: "Thank you, goodbye!"}
      - {do: leave, via: entrance}
