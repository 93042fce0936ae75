"""The names, drinks and interests a Receptionist robot is told to expect, per rulebook year.

The RoboCup@Home committee publishes the name list before the competition; these are the lists
of the years' GPSR/Receptionist command generators as we know them (a team overrides them with
``--param names=[...]``); we could not verify the 2019 list, so 2019 takes both. Drinks
and interests are the usual objects and hobbies lists.
"""

from __future__ import annotations

NAMES_2019 = (
    "Alex", "Charlie", "Elizabeth", "Francis", "Jennifer", "Linda", "Mary", "Patricia",
    "Robin", "Skyler", "James", "John", "Michael", "Robert", "William",
)  # fmt: skip
NAMES_2023 = (
    "Adel", "Angel", "Axel", "Charlie", "Jane", "Jules", "Morgan", "Paris", "Robin", "Simone",
)  # fmt: skip

NAMES: dict[str, tuple[str, ...]] = {
    "2019": tuple(dict.fromkeys(NAMES_2019 + NAMES_2023)),
    "2023": NAMES_2023,
    "2024": NAMES_2023,
    "2025": NAMES_2023,
    "2026": NAMES_2023,
}

DRINKS = (
    "water", "cola", "milk", "orange juice", "apple juice", "tea", "coffee", "iced tea",
    "lemonade", "beer", "wine", "soda", "red wine", "hot chocolate",
)  # fmt: skip

INTERESTS = (
    "football", "robotics", "cooking", "music", "reading", "painting", "dancing", "hiking",
    "chess", "photography", "gardening", "movies", "swimming", "travelling",
)  # fmt: skip
