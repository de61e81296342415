"""pathbench.report.stats against scipy and hand-computed answers."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest
from scipy import stats as sps

from pathbench.analysis import stats
from pathbench.report import paper_values

T3 = paper_values.TABLES[2].runs  # the paper's Table 3: ten paired runs of pio and pio_improved


def test_wilcoxon_is_scipys():
    x = np.array([3.0, 5.5, 2.0, 8.0, 7.25, 4.0, 6.5, 9.0, 1.5, 5.0])
    y = np.array([2.0, 6.0, 0.5, 4.0, 7.0, 1.0, 3.75, 9.5, 2.75, 5.125])
    res = stats.wilcoxon_paired(x, y)
    ref = sps.wilcoxon(x, y)
    assert res.test == "wilcoxon" and res.n == 10
    assert (res.statistic, res.p) == pytest.approx((ref.statistic, ref.pvalue), rel=1e-12)


def test_wilcoxon_sees_ties_that_float_noise_hides():
    # Table 3 has |d| = 0.123 twice, but 51.264 - 51.387 and 51.383 - 51.260 differ in the
    # last bits; scipy on the raw values misses the tie, on differences rounded to 9 places not.
    x, y = np.array(T3["pio"]["length"]), np.array(T3["pio_improved"]["length"])
    res = stats.wilcoxon_paired(x, y)
    assert res.p == pytest.approx(sps.wilcoxon(np.round(x - y, 9)).pvalue, rel=1e-12)
    assert res.p != pytest.approx(sps.wilcoxon(x, y).pvalue, rel=1e-6)


def test_wilcoxon_drops_zero_differences_like_scipy():
    x = np.array([1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0])
    y = np.array([1.0, 2.5, 2.0, 5.5, 4.0, 6.0, 9.0, 7.5])
    res = stats.wilcoxon_paired(x, y)
    assert res.n == 8  # pairs compared; the two zero differences are dropped by the test itself
    assert res.p == pytest.approx(sps.wilcoxon(x, y, zero_method="wilcox").pvalue, rel=1e-12)


def test_identical_samples_are_reported_without_a_warning():
    x = np.full(10, 49.920310216782966)
    y = x + np.where(np.arange(10) % 2, 1e-14, 0.0)  # the same path, last-bit noise
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        paired = stats.wilcoxon_paired(x, y)
        unpaired = stats.mann_whitney(x, y)
        ci = stats.diff_ci(x, y, paired=False)
    assert (paired.test, paired.p) == ("identical", 1.0)
    assert (unpaired.test, unpaired.p) == ("identical", 1.0)
    assert ci == (0.0, 0.0)


def test_mann_whitney_is_scipys():
    x, y = np.array(T3["pio"]["local_f"]), np.array(T3["pio_improved"]["local_f"])
    res = stats.mann_whitney(x, y)
    ref = sps.mannwhitneyu(x, y, alternative="two-sided")
    assert res.test == "mann-whitney"
    assert (res.statistic, res.p) == pytest.approx((ref.statistic, ref.pvalue), rel=1e-12)


def test_no_data_is_none_not_an_error():
    assert stats.wilcoxon_paired([], []).test == "none"
    assert stats.mann_whitney([1.0], [np.inf]).test == "none"


def test_holm_on_known_p_values():
    # sorted: 0.005 * 4 = 0.02, 0.01 * 3 = 0.03, 0.03 * 2 = 0.06, 0.04 * 1 = 0.04 -> 0.06 (monotone)
    assert stats.holm([0.01, 0.04, 0.03, 0.005]) == pytest.approx([0.03, 0.06, 0.06, 0.02])
    out = stats.holm([0.02, math.nan, 0.04])  # NaN is neither adjusted nor counted
    assert out[0] == pytest.approx(0.04) and math.isnan(out[1]) and out[2] == pytest.approx(0.04)
    assert list(stats.holm([0.6, 0.7])) == [1.0, 1.0]
    assert stats.holm([]).size == 0


def test_a12_on_a_hand_computed_case():
    # 3 vs 2 and 3 vs 2 are greater, 2 vs 2 twice equal, the other five smaller: (2 + 2/2) / 9
    assert stats.a12([1, 2, 3], [2, 2, 4]) == pytest.approx(1 / 3)
    assert stats.a12([1, 2, 3], [1, 2, 3]) == 0.5
    assert stats.a12([2.0], [1.0]) == 1.0
    # paired: differences 0, 1, -1 -> (1 + 1/2) / 3
    assert stats.a12_paired([1, 2, 3], [1, 1, 4]) == pytest.approx(0.5)
    assert stats.a12_paired([2, 3], [1, 1]) == 1.0


def test_a12_magnitudes():
    assert [stats.a12_magnitude(v) for v in (0.5, 0.45, 0.43, 0.62, 0.3, 0.0)] == [
        "negligible", "negligible", "small", "small", "medium", "large"]


def test_bootstrap_ci_is_seeded_and_contains_the_mean():
    x = np.array(paper_values.TABLES[0].runs["aco"]["length"])
    first, second = stats.mean_ci(x), stats.mean_ci(x)
    assert first == second
    assert first[0] < x.mean() < first[1]
    assert first[1] - first[0] < 2 * x.std()  # a CI of the mean, not of the data


def test_bootstrap_edge_cases():
    assert stats.mean_ci([3.0, 3.0, 3.0]) == (3.0, 3.0)
    assert all(math.isnan(v) for v in stats.mean_ci([1.0]))
    x, y = np.array([1.0, 2.0, 4.0, 3.0]), np.array([0.5, 1.0, 3.0, 3.5])
    assert stats.diff_ci(x, y, paired=True) == stats.mean_ci(x - y)
    low, high = stats.diff_ci(x, y, paired=False)
    assert low < x.mean() - y.mean() < high
