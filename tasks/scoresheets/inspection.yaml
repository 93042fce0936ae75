# Robot Inspection: a procedure of the RoboCup@Home general rules (every year) with no official
# score sheet; athome scores it with this small sheet so the trial has a measurable outcome.
# Each item's `judge` is read by a referee (the simulator's reads ground truth); see
# docs/scoresheets.md for the judge types.
task: inspection
rules: all
time_limit_s: 300
items:
  - id: enter_arena
    kind: main
    points: 100
    times: 1
    what: "enter the arena through the entrance door once the referee opened it"
    judge: {type: robot_passed_door, door: entrance, into: inside}
  - id: stop_at_inspection_point
    kind: main
    points: 100
    times: 1
    what: "stop at the inspection point (within 0.5 m) for at least 2 s"
    judge: {type: robot_stopped_at, location: inspection_point, within_m: 0.5, still_for_s: 2.0}
  - id: leave_arena
    kind: main
    points: 100
    times: 1
    what: "leave the arena through the exit door after the inspection"
    judge: {type: robot_passed_door, door: exit, into: outside, after: stop_at_inspection_point}
  - id: collision
    kind: penalty
    points: 30
    times: 3
    what: "touch a wall, a piece of furniture, a door or a person"
    judge: {type: collision}
