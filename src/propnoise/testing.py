"""Test helpers for users' and our own derivative checks."""

from openmdao.utils.assert_utils import assert_check_totals


def assert_all_totals(totals_data, atol=1e-6, rtol=1e-6):
    """Assert every (of, wrt) pair of ``Problem.check_totals`` output, like
    :func:`openmdao.utils.assert_utils.assert_check_totals`.

    OpenMDAO 3.45's ``assert_check_totals`` compares only the *first* pair of the dict it is
    given (its loop over the pairs ends in a ``break``), so a wrong derivative in any later
    pair passes unseen. This calls it once per pair.

    Returns the number of pairs checked (so a test can also assert that none went missing).
    """
    if not totals_data:
        raise AssertionError("check_totals returned no (of, wrt) pairs to compare")
    for key, pair in totals_data.items():
        assert_check_totals({key: pair}, atol=atol, rtol=rtol)
    return len(totals_data)
