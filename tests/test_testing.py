"""propnoise.testing.assert_all_totals must catch a wrong derivative in any pair, not just the
first one (OpenMDAO 3.45's assert_check_totals compares only the first)."""

import numpy as np
import pytest

from propnoise.testing import assert_all_totals


def _pair(j_fd, j_rev):
    return {"J_fd": np.atleast_2d(j_fd), "J_rev": np.atleast_2d(j_rev)}


def test_a_wrong_later_pair_is_caught():
    data = {("y", "a"): _pair(1.0, 1.0), ("y", "b"): _pair(2.0, 2.5)}
    with pytest.raises(ValueError, match="'y' w.r.t 'b'"):
        assert_all_totals(data)


def test_matching_pairs_pass_and_are_counted():
    data = {("y", "a"): _pair(1.0, 1.0 + 1e-9), ("y", "b"): _pair(2.0, 2.0)}
    assert assert_all_totals(data) == 2


def test_empty_check_is_an_error():
    with pytest.raises(AssertionError, match="no \\(of, wrt\\) pairs"):
        assert_all_totals({})
