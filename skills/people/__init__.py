"""People skills over the camera pipeline and the people tracker: find a person by criteria,
describe a guest (see docs/perception.md, "Skills").

- :mod:`.sightings`: each new camera frame through the per-frame pipeline and the shared
  :class:`~world_model.people_tracker.PeopleTracker` (one per people model), with a wave
  detector per track;
- :mod:`.criteria`: who is wanted (anyone, a name, a description, waving, not yet greeted,
  in a room);
- :mod:`.search_plan`: where to look (head pans, a turn, a room's viewpoints);
- :mod:`.find_person`: the ``FindPerson`` skill; :mod:`.describe_guest`: ``DescribeGuest``.
"""
