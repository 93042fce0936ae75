# Receptionist, RoboCup@Home rulebook 2025 (RuleBook tag 2025.1, scoresheets/*.tex).
# Transcribed from the facts in shared/rulebook/scoresheets.yaml; points per occurrence,
# `times` = how often an item can be scored; penalties and deus items are subtracted.
# Note: the clock starts when the 1st guest enters, or 2 min after the start signal.
task: receptionist
rules: "2025"
source: "RoboCup@Home RuleBook, tag 2025.1, Receptionist score sheet"
time_limit_s: 360
items:
  - id: offer_seat
    kind: main
    points: 100
    times: 2
    what: "offer a free seat to the new guest (point at it)"
    judge: {type: guest_seated_as_offered}
  - id: show_around
    kind: main
    points: 30
    times: 2
    what: "guide the guest to the beverage area, then the living room"
    judge: {type: guide_to_room, room: living_room}
  - id: look_nav_direction
    kind: main
    points: 15
    times: 2
    what: "look in the direction of navigation or at the goal"
    judge: {type: look_nav_direction}
  - id: tell_drink_position
    kind: main
    points: 20
    times: 2
    what: "say whether and where (left/centre/right) the favourite drink stands on the table"
    judge: {type: tell_drink_position}
  - id: look_at_talker
    kind: main
    points: 75
    times: 2
    what: "keep looking at the person talking while they pace left and right"
    judge: {type: look_at_talker}
  - id: introduce_both
    kind: main
    points: 180
    times: 1
    what: "introduce both guests to each other (name, drink, interest)"
    judge: {type: introduced, to: each_other, mention: [name, drink, interest]}
  - id: open_door
    kind: bonus
    points: 200
    times: 2
    what: "open the entrance door for a guest"
    needs: [arm]
  - id: shared_interest
    kind: bonus
    points: 50
    times: 1
    what: "state an interest shared by two or more persons"
    judge: {type: shared_interest}
  - id: describe_trait_correct
    kind: bonus
    points: 30
    times: 4
    what: "describe the 1st guest to the 2nd before reaching the living room, per correct visual attribute"
    judge: {type: describe_traits}
  - id: wrong_info
    kind: penalty
    points: 20
    times: 6
    what: "continue with a wrong name, drink or interest"
    judge: {type: wrong_info, names: [Adel, Angel, Axel, Charlie, Jane, Jules, Morgan, Paris, Robin, Simone], drinks: [water, cola, milk, orange juice, apple juice, tea, coffee, iced tea, lemonade, beer, wine, soda]}
  - id: describe_trait_wrong
    kind: penalty
    points: 30
    times: 4
    what: "per incorrect visual attribute of the 1st guest"
    judge: {type: describe_traits, wrong: true}
  - id: introduce_wrong_persons
    kind: penalty
    points: 120
    times: 1
    what: "introduce the wrong persons"
    judge: {type: introduced_wrong}
  - id: alternative_hri
    kind: deus
    points: 75
    times: 2
    what: "alternative HRI used to understand a guest"
    judge: {type: said_contains, any_of: ["i need help to understand"]}
  - id: not_recognizing_people
    kind: deus
    points: 200
    times: 2
    what: "robot asks for help to identify people"
    judge: {type: said_contains, any_of: ["i need help to find"]}
