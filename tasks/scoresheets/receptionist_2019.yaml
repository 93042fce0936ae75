# Receptionist, RoboCup@Home rulebook 2019 (RuleBook tag 2019.v1, scoresheets/*.tex).
# Transcribed from the facts in shared/rulebook/scoresheets.yaml; points per occurrence,
# `times` = how often an item can be scored; penalties and deus items are subtracted.
# Note: part of the Party Host scenario.
task: receptionist
rules: "2019"
source: "RoboCup@Home RuleBook, tag 2019.v1, Receptionist score sheet"
time_limit_s: 300
items:
  - id: introduce_guest1_to_host
    kind: main
    points: 100
    times: 1
    what: "introduce the 1st guest to the host (John)"
    judge: {type: introduced, to: host, guest: 1}
  - id: seat_guest1
    kind: main
    points: 150
    times: 1
    what: "offer an empty seat to the 1st guest"
    judge: {type: guest_seated_as_offered, guest: 1}
  - id: introduce_guest2
    kind: main
    points: 100
    times: 1
    what: "introduce the 2nd guest to the host and the 1st guest"
    judge: {type: introduced, to: everyone, guest: 2}
  - id: seat_guest2
    kind: main
    points: 150
    times: 1
    what: "offer an empty seat to the 2nd guest"
    judge: {type: guest_seated_as_offered, guest: 2}
  - id: misunderstood_name
    kind: penalty
    points: 50
    times: 2
    what: "continue with a misunderstood guest name"
    judge: {type: wrong_info, names: [Alex, Charlie, Elizabeth, Francis, Jennifer, Linda, Mary, Patricia, Robin, Skyler, James, John, Michael, Robert, William, Adel, Angel, Axel, Jane, Jules, Morgan, Paris, Simone]}
  - id: open_door
    kind: bonus
    points: 200
    times: 2
    what: "open the entrance door for a guest"
    needs: [arm]
  - id: oldest_on_sofa
    kind: bonus
    points: 100
    times: 1
    what: "seat the oldest person on the sofa"
    judge: {type: oldest_on_sofa}
