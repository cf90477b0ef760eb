"""Numbers in figure titles: a coordinate on a symmetry line (often ±1e-19 mm) reads 0.00, not
-0.00; other values keep their sign and are rounded as plain formatting rounds them."""

from solver.plots.common import fixed


def test_a_value_that_rounds_to_zero_has_no_sign():
    assert fixed(-1.089e-19) == "0.00"
    assert fixed(-0.004) == "0.00"
    assert fixed(-0.0) == "0.00"


def test_other_values_keep_their_sign_and_digits():
    assert fixed(-0.0123) == "-0.01"
    assert fixed(0.2998) == "0.30"
    assert fixed(2.41, 1) == "2.4"
    assert fixed(-2.46, 3) == "-2.460"
