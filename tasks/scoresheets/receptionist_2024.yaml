# Receptionist, RoboCup@Home rulebook 2024 (RuleBook tag 2024.2, scoresheets/*.tex).
# Transcribed from the facts in shared/rulebook/scoresheets.yaml; points per occurrence,
# `times` = how often an item can be scored; penalties and deus items are subtracted.
task: receptionist
rules: "2024"
source: "RoboCup@Home RuleBook, tag 2024.2, Receptionist score sheet"
time_limit_s: 300
items:
  - id: guide_to_group
    kind: main
    points: 15
    times: 2
    what: "guide the guest to the other guests"
    judge: {type: guide_to_room, room: living_room}
  - id: look_nav_direction
    kind: main
    points: 50
    times: 2
    what: "look in the direction of navigation or at the goal"
    judge: {type: look_nav_direction}
  - id: introduce
    kind: main
    points: 50
    times: 2
    what: "introduce the new guest to every other guest and the host"
    judge: {type: introduced, to: everyone}
  - id: offer_seat
    kind: main
    points: 100
    times: 2
    what: "offer a free seat to the new guest (point at it)"
    judge: {type: guest_seated_as_offered}
  - id: look_at_talker
    kind: main
    points: 25
    times: 2
    what: "look at the person talking"
    judge: {type: look_at_talker}
  - id: look_at_introduced
    kind: main
    points: 50
    times: 2
    what: "look at the person the guest is introduced to"
    judge: {type: introduced, to: everyone, while_looking: true}
  - id: social_performance
    kind: main
    points: 50
    times: 1
    what: "referees' qualitative survey of social performance, scored 1-5"
    unjudgeable: "a referees' qualitative survey (1-5)"
  - id: open_door
    kind: bonus
    points: 100
    times: 2
    what: "open the entrance door for a guest"
    needs: [arm]
  - id: describe_trait_correct
    kind: bonus
    points: 30
    times: 4
    what: "describe the 1st guest to the 2nd, per correct attribute"
    judge: {type: describe_traits}
  - id: describe_trait_wrong
    kind: penalty
    points: 30
    times: 4
    what: "describe the 1st guest to the 2nd, per incorrect attribute"
    judge: {type: describe_traits, wrong: true}
  - id: wrong_info
    kind: penalty
    points: 50
    times: 1
    what: "continue with a wrong name or drink"
    judge: {type: wrong_info, names: [Adel, Angel, Axel, Charlie, Jane, Jules, Morgan, Paris, Robin, Simone], drinks: [water, cola, milk, orange juice, apple juice, tea, coffee, iced tea, lemonade, beer, wine, soda]}
  - id: inappropriate_gaze
    kind: penalty
    points: 50
    times: 1
    what: "persistent gaze away from the conversational partner"
    judge: {type: gaze_away_from_partner}
  - id: gaze_not_nav
    kind: penalty
    points: 10
    times: 1
    what: "persistent gaze not in the direction of navigation while moving"
    judge: {type: look_nav_direction, penalise: true, min_share: 0.5}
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
