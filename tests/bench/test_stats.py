"""The bench statistics against values computed by hand."""

from __future__ import annotations

import math

import pytest

from racas.bench.stats import Summary, holm, mean, standard_error, student_t


def test_mean_and_standard_error_by_hand():
    values = [10, 12, 14, 16]  # mean 13; squared deviations 9+1+1+9 = 20; s^2 = 20/3
    assert mean(values) == 13
    assert standard_error(values) == pytest.approx(math.sqrt(20 / 3 / 4))  # 1.2910
    assert Summary.of(values).text() == "13.00 ± 1.29"


def test_standard_error_needs_two_values():
    assert standard_error([7]) is None
    assert Summary.of([7]).text() == "7.00 ± n/a"
    assert Summary.of([]).text() == "-"


def test_constant_sample_has_zero_error_like_the_papers_baseline():
    assert Summary.of([25] * 10).text() == "25.00 ± 0.00"


def test_student_t_by_hand_two_degrees_of_freedom():
    # a = [1, 3], b = [4, 6]: means 2 and 5, each variance 2, pooled variance 2,
    # standard error of the difference sqrt(2 * (1/2 + 1/2)) = sqrt(2): t = -3 / sqrt(2).
    # With df = 2 the two-sided p is 1 - |t| / sqrt(2 + t^2) = 1 - sqrt(4.5 / 6.5) = 1 - 3 / sqrt(13).
    test = student_t([1, 3], [4, 6])
    assert test.df == 2
    assert test.t == pytest.approx(-3 / math.sqrt(2))
    assert test.p == pytest.approx(1 - 3 / math.sqrt(13))  # 0.16795


def test_student_t_by_hand_pooled_variance():
    # a = [1, 2, 3, 4], b = [3, 4, 5, 6]: means 2.5 and 4.5, each variance 5/3 (pooled 5/3);
    # se = sqrt(5/3 * (1/4 + 1/4)) = sqrt(5/6); t = -2 / sqrt(5/6) = -2.19089, df = 6.
    test = student_t([1, 2, 3, 4], [3, 4, 5, 6])
    assert test.df == 6
    assert test.t == pytest.approx(-2 / math.sqrt(5 / 6))
    assert 0.05 < test.p < 0.1


def test_student_t_undefined_cases():
    assert student_t([25, 25, 25], [25, 25, 25]).p is None  # both constant and equal
    assert student_t([3], [4, 5]).t is None  # fewer than two values on a side
    separated = student_t([25, 25, 25], [10, 10, 10])  # constant but different: certain
    assert separated.p == 0.0


def test_holm_bonferroni_by_hand():
    # sorted: 0.005 (x4 = 0.02), 0.01 (x3 = 0.03), 0.03 (x2 = 0.06), 0.04 (x1 = 0.04 -> 0.06, monotone)
    assert holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])


def test_holm_caps_at_one_and_keeps_undefined():
    assert holm([0.5, None, 0.6]) == [pytest.approx(1.0), None, pytest.approx(1.0)]
    assert holm([]) == []
