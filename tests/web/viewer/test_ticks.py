"""Facts about the fixed chart axes: fitted ranges, aligned zeros, readable labels."""

from __future__ import annotations

import numpy as np

from cartpole_ftc.viewer.ticks import (
    LOG_FLOOR,
    fitted_range,
    label,
    linear_ticks,
    log_clamped,
    log_ticks,
    symmetric_range,
)


def test_a_tiny_change_gets_its_own_range_and_labels_that_tell_it_apart():
    # Ĝ of scenario-2 moves from 0.21885 to 0.21893 N: 8e-5 N must be visible.
    low, high = fitted_range(np.array([0.21885, 0.21893]))
    assert 0.21884 < low < 0.21885 and 0.21893 < high < 0.21894
    found = linear_ticks(low, high)
    assert len(found.splits) >= 3
    assert len(set(found.labels)) == len(found.labels)
    assert all(label.startswith("0.2188") or label.startswith("0.2189") for label in found.labels)


def test_a_flat_signal_still_gets_a_span():
    low, high = fitted_range(np.full(10, 0.1))
    assert low < 0.1 < high and high - low < 1e-3
    assert fitted_range(np.zeros(5)) == (-1.0, 1.0)
    assert fitted_range(np.array([np.nan])) == (-1.0, 1.0)


def test_symmetric_ranges_put_zero_in_the_middle_of_both_scales():
    for values in (np.array([1.0, -0.2]), np.array([0.5, 1.1]), np.array([-3e-4, 1e-5])):
        low, high = symmetric_range(values)
        assert low == -high and high >= np.abs(values).max()


def test_zero_is_a_tick_when_the_range_holds_it():
    found = linear_ticks(-1.06, 1.06)
    assert 0.0 in found.splits and "0" in found.labels
    assert all(-1.06 <= v <= 1.06 for v in found.splits)


def test_five_digit_forces_get_an_axis_wide_enough_for_their_labels():
    narrow = linear_ticks(-1.5, 1.5)
    wide = linear_ticks(-13000.0, 13000.0)
    assert max(len(label) for label in wide.labels) >= 5
    assert wide.size > narrow.size
    assert wide.size >= 7 * max(len(label) for label in wide.labels)


def test_labels_carry_the_decimals_their_step_needs():
    assert label(0.21886, 2e-5) == "0.21886"
    assert label(12000.0, 5000.0) == "12000"
    assert label(0.0, 0.1) == "0"
    assert label(2.5e7, 1e7) == "2.5e+07"


def test_the_log_axis_runs_in_decades_from_ten_down_to_the_floor():
    found = log_ticks()
    assert found.low == LOG_FLOOR and found.high == 10.0
    assert found.splits[0] == 1e-12 and found.splits[-1] == 1.0
    assert "1e-6" in found.labels and "1" in found.labels


def test_zeros_are_drawn_at_the_log_floor_and_nan_stays_a_gap():
    clamped = log_clamped(np.array([0.0, 1e-15, 1e-3, np.nan]))
    assert clamped[0] == LOG_FLOOR and clamped[1] == LOG_FLOOR and clamped[2] == 1e-3
    assert np.isnan(clamped[3])


def test_every_axis_gets_at_least_three_round_ticks():
    for low, high in ((0.2188452, 0.2189348), (-1.0, 1.0), (0.0, 130.0), (-13000.0, 2.0)):
        found = linear_ticks(low, high)
        assert 3 <= len(found.splits) <= 9
        assert all(low <= v <= high for v in found.splits)
        assert all(len(f"{v!r}") < 14 for v in found.splits)  # no 0.21885000000000002
