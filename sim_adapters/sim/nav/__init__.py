"""Navigation algorithms of the embedded simulator (a stand-in for Nav2).

Plain numpy geometry, an occupancy grid, an A* planner, a pure-pursuit path
follower, differential-drive kinematics and collision checks. Nothing here knows
the scenario file format; everything takes plain arrays in the map frame [m].
"""
