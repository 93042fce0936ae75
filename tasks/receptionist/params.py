"""What a team tells its Receptionist robot before the test (``--param NAME=VALUE``)."""

from __future__ import annotations

from pydantic import Field

from executive.params import TaskParams


class ReceptionistParams(TaskParams):
    """The host (announced before the test), the places of the map, the vocabulary."""

    host_name: str = Field(default="Charlie", min_length=1)
    host_drink: str = Field(default="milk", min_length=1)
    host_interest: str | None = None
    guests: int = Field(default=2, ge=1, le=4)
    wait_spot: str = "hallway"
    """Where the robot waits for the doorbell (its start spot in 2026)."""
    door_spot: str = "entrance"
    """Where a guest stands at the door (a named location outside the entrance)."""
    living_room: str = "living_room"
    """Where guests are led (a named location)."""
    beverage_spot: str = "beverage_table"
    """2025: where the guest is shown the drinks (a named location)."""
    exit_spot: str = "exit"
    """Where the robot leaves the arena (a named location)."""
    room: str = "living_room"
    """The room whose seats are offered (a room of the map)."""
    names: list[str] | None = None
    drinks: list[str] | None = None
    interests: list[str] | None = None
