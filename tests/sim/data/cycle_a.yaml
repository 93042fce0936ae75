extends: cycle_b
name: cycle_a
