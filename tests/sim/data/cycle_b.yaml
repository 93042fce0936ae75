extends: cycle_a
name: cycle_b
