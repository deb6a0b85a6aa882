"""The statistics of the paper's Table II: mean, standard error, Student's t-test, Holm-Bonferroni."""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass


def mean(values: Sequence[float]) -> float | None:
    return sum(values) / len(values) if values else None


def standard_error(values: Sequence[float]) -> float | None:
    """Sample standard deviation (n - 1) over sqrt(n); None below two values."""
    n = len(values)
    if n < 2:
        return None
    m = sum(values) / n
    variance = sum((v - m) ** 2 for v in values) / (n - 1)
    return math.sqrt(variance / n)


@dataclass
class TTest:
    """Student's two-sided t-test of equal means (pooled variance), as the paper uses."""

    t: float | None
    p: float | None
    df: int


def student_t(a: Sequence[float], b: Sequence[float]) -> TTest:
    """``scipy.stats.ttest_ind(a, b, equal_var=True)``; None where it is undefined (fewer than
    two values on a side, or both samples constant and equal)."""
    df = len(a) + len(b) - 2
    if len(a) < 2 or len(b) < 2:
        return TTest(None, None, max(df, 0))
    from scipy.stats import ttest_ind

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RuntimeWarning)  # constant samples: precision notes
        result = ttest_ind(list(a), list(b), equal_var=True)
    t, p = float(result.statistic), float(result.pvalue)
    return TTest(None if math.isnan(t) else t, None if math.isnan(p) else p, df)


def holm(pvalues: Sequence[float | None]) -> list[float | None]:
    """Holm-Bonferroni adjusted p-values (step-down, monotone, capped at 1), in input order.

    The family is the defined p-values; a None stays None. Compare the result with alpha.
    """
    indexed = sorted(((p, i) for i, p in enumerate(pvalues) if p is not None))
    m = len(indexed)
    adjusted: list[float | None] = [None] * len(pvalues)
    running = 0.0
    for rank, (p, i) in enumerate(indexed):
        running = max(running, min(1.0, (m - rank) * p))
        adjusted[i] = running
    return adjusted


@dataclass
class Summary:
    """Mean +- standard error of a sample, with its size."""

    n: int
    mean: float | None
    se: float | None

    @classmethod
    def of(cls, values: Sequence[float]) -> Summary:
        return cls(len(values), mean(values), standard_error(values))

    def text(self, digits: int = 2) -> str:
        if self.mean is None:
            return "-"
        se = "n/a" if self.se is None else f"{self.se:.{digits}f}"
        return f"{self.mean:.{digits}f} ± {se}"
