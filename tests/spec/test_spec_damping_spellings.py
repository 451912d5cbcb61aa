"""Two spellings of one damping coefficient are refused; the drift model's β and α series are
different coefficients (seed 000's C(β) and its vertical-plane counterpart C(α))."""

from __future__ import annotations

import pytest

from rovhydro.spec._checks import check_damping_entries


def test_beta_and_alpha_fourier_terms_are_different_coefficients():
    check_damping_entries({"CX_c0": -0.5, "CXa_c0": -0.4, "CZa_s1": 0.1, "CY_s1": 0.2})


def test_one_coefficient_written_two_ways_is_refused():
    with pytest.raises(ValueError, match="same coefficient written two ways"):
        check_damping_entries({"Xu|u|": -300.0, "X|u|u": -310.0})
