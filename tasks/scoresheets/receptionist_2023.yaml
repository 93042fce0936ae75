# Receptionist, RoboCup@Home rulebook 2023 (RuleBook tag 2023.2, scoresheets/*.tex).
# Transcribed from the facts in shared/rulebook/scoresheets.yaml; points per occurrence,
# `times` = how often an item can be scored; penalties and deus items are subtracted.
task: receptionist
rules: "2023"
source: "RoboCup@Home RuleBook, tag 2023.2, Receptionist score sheet"
time_limit_s: 300
items:
  - id: introduce_and_seat
    kind: main
    points: 250
    times: 2
    what: "introduce the new guest to every other guest and offer a seat"
    judge: {type: introduced, to: everyone, seated: true}
  - id: look_at_talker
    kind: main
    points: 50
    times: 1
    what: "look at the person talking"
    judge: {type: look_at_talker}
  - id: look_at_introduced
    kind: main
    points: 50
    times: 1
    what: "look at the person the guest is introduced to"
    judge: {type: introduced, to: everyone, while_looking: true}
  - id: look_nav_direction
    kind: main
    points: 50
    times: 1
    what: "look in the direction of navigation"
    judge: {type: look_nav_direction}
  - id: wrong_info
    kind: penalty
    points: 50
    times: 2
    what: "continue with a wrong name or drink"
    judge: {type: wrong_info, names: [Adel, Angel, Axel, Charlie, Jane, Jules, Morgan, Paris, Robin, Simone], drinks: [water, cola, milk, orange juice, apple juice, tea, coffee, iced tea, lemonade, beer, wine, soda]}
  - id: inappropriate_gaze
    kind: penalty
    points: 50
    times: 2
    what: "persistent gaze away from the conversational partner"
    judge: {type: gaze_away_from_partner}
  - id: gaze_not_nav
    kind: penalty
    points: 50
    times: 1
    what: "persistent gaze not in the direction of navigation while moving"
    judge: {type: look_nav_direction, penalise: true, min_share: 0.5}
  - id: open_door
    kind: bonus
    points: 100
    times: 2
    what: "open the entrance door for a guest"
    needs: [arm]
  - id: describe_guest1
    kind: bonus
    points: 150
    times: 1
    what: "describe the 1st guest to the 2nd guest (at least 4 traits)"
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
