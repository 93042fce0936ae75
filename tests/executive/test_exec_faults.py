"""The ``--faults`` list: names, ``all``, order and the error for unknown names."""

from __future__ import annotations

import pytest

from executive.adapter import FAULT_NAMES, FaultsError, parse_faults


def test_names_come_back_in_canonical_order_once() -> None:
    got = parse_faults(" swapped_seats, speech_errors ,swapped_seats")
    assert got == ("speech_errors", "swapped_seats")


def test_all_and_empty() -> None:
    assert parse_faults("all") == FAULT_NAMES
    assert parse_faults("nav_failures,all") == FAULT_NAMES
    assert parse_faults("") == ()
    assert parse_faults(" , ") == ()


def test_unknown_name_is_one_line_naming_it() -> None:
    with pytest.raises(FaultsError) as info:
        parse_faults("laser_bursts,Laser_Bursts,bogus")
    msg = str(info.value)
    assert "\n" not in msg
    assert "'Laser_Bursts'" in msg and "'bogus'" in msg and "laser_bursts," in msg
