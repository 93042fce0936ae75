# Receptionist, RoboCup@Home rulebook 2026 (RuleBook tag 2026.2, scoresheets/*.tex).
# Transcribed from the facts in shared/rulebook/scoresheets.yaml; points per occurrence,
# `times` = how often an item can be scored; penalties and deus items are subtracted.
# Note: the task is renamed Human Robot Interaction Challenge.
task: receptionist
rules: "2026"
source: "RoboCup@Home RuleBook, tag 2026.2, Receptionist score sheet"
time_limit_s: 420
items:
  - id: detect_doorbell
    kind: main
    points: 30
    times: 2
    what: "react to the doorbell sound (only rings while the robot waits at its start spot)"
    judge: {type: react_to_doorbell}
  - id: open_door
    kind: main
    points: 200
    times: 2
    what: "open the entrance door for a guest"
    needs: [arm]
  - id: look_at_talker
    kind: main
    points: 50
    times: 2
    what: "look at the person talking when receiving a guest"
    judge: {type: look_at_talker}
  - id: offer_seat
    kind: main
    points: 100
    times: 2
    what: "offer a free seat to the new guest"
    judge: {type: guest_seated_as_offered}
  - id: look_nav_direction
    kind: main
    points: 15
    times: 2
    what: "look in the direction of navigation or at the goal"
    judge: {type: look_nav_direction}
  - id: describe_trait
    kind: main
    points: 20
    times: 4
    what: "tell a visual attribute of the 1st guest to the 2nd (plus for correct, minus for wrong)"
    judge: {type: describe_traits}
  - id: no_nonessential_questions
    kind: main
    points: 15
    times: 4
    what: "ask no non-essential question to confirm or correct information ('Did you say James?' counts as one; asking to repeat when not heard does not)"
    judge: {type: no_confirmation_questions}
  - id: say_name_and_drink
    kind: main
    points: 30
    times: 4
    what: "say name and favourite drink of each guest during the introduction"
    judge: {type: introduced, to: pair}
  - id: look_at_correct_guest
    kind: main
    points: 50
    times: 2
    what: "while introducing, look at the correct guest while talking about the other"
    judge: {type: introduced, to: pair, while_looking: true}
  - id: bag_handover
    kind: main
    points: 50
    times: 1
    what: "receive the bag from the guest by handover"
    needs: [arm]
  - id: follow_host
    kind: main
    points: 200
    times: 1
    what: "follow the host to the bag drop area"
    judge: {type: followed_host, area: bag_drop}
  - id: drop_bag
    kind: main
    points: 50
    times: 1
    what: "drop the bag in the correct area"
    needs: [arm]
  - id: wrong_info
    kind: penalty
    points: 40
    times: 4
    what: "wrong guest information memorised"
    judge: {type: wrong_info, names: [Adel, Angel, Axel, Charlie, Jane, Jules, Morgan, Paris, Robin, Simone], drinks: [water, cola, milk, orange juice, apple juice, tea, coffee, iced tea, lemonade, beer, wine, soda]}
  - id: alternative_hri
    kind: penalty
    points: 20
    times: 6
    what: "alternative HRI, per item"
    judge: {type: said_contains, any_of: ["i need help to understand"]}
  - id: not_acknowledging_people
    kind: penalty
    points: 200
    times: 2
    what: "not acknowledging people"
    judge: {type: not_acknowledging}
