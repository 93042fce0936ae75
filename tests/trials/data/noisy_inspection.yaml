# Robot Inspection with a very poor speech recogniser: most of what the referee says is lost
# or garbled, so the robot has to keep listening (and ask again) until it understands.
extends: apartment_inspection
name: noisy_inspection
description: Robot Inspection with a recogniser that corrupts 70% of utterances.
speech:
  error_rate: 0.7
  error_mix: {similar_word: 0.2, dropped_words: 0.3, silence: 0.5}
