# Score sheet of the example task (not a RoboCup@Home task; shaped like one).
task: greet_visitor
rules: all
time_limit_s: 120
items:
  - id: greet_visitor
    kind: main
    points: 100
    times: 1
    what: "welcome the visitor"
    judge: {type: said_contains, any_of: [welcome]}
  - id: tell_the_time
    kind: main
    points: 100
    times: 1
    what: "tell the visitor the time, after welcoming them"
    judge: {type: said_contains, any_of: [the time is], after: greet_visitor}
  - id: collision
    kind: penalty
    points: 30
    times: 3
    what: "touch a wall, a piece of furniture, a door or a person"
    judge: {type: collision}
