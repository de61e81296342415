"""The report's 95% CIs: scipy's BCa bootstrap below NORMAL_ABOVE values, normal theory above;
both cover a known mean 95% of the time on skewed synthetic data (seeded)."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from scipy import stats as sps

from pathbench.analysis import stats

NOMINAL = 0.95


def coverage(intervals: list[tuple[float, float]], truth: float) -> tuple[float, float, float]:
    """Fraction of intervals holding ``truth``; fractions missing it below and above."""
    lo, hi = np.array(intervals).T
    return float(np.mean((lo <= truth) & (truth <= hi))), float(np.mean(truth < lo)), \
        float(np.mean(truth > hi))


def assert_covers(intervals: list[tuple[float, float]], truth: float, tolerance: float) -> None:
    """Coverage within ``tolerance`` of 95%, and neither tail missing more than twice its 2.5%."""
    inside, below, above = coverage(intervals, truth)
    assert abs(inside - NOMINAL) <= tolerance, (inside, below, above)
    assert below <= 0.05 and above <= 0.05, (inside, below, above)


def test_the_coverage_check_rejects_a_90_and_a_99_percent_interval():
    rng = np.random.default_rng(1)
    samples = rng.exponential(1.0, (2000, 6000))
    m, se = samples.mean(axis=1), samples.std(axis=1, ddof=1) / np.sqrt(6000)
    for z in (sps.norm.ppf(0.95), sps.norm.ppf(0.995)):  # 90% and 99% intervals
        with pytest.raises(AssertionError):
            assert_covers(list(zip(m - z * se, m + z * se, strict=True)), 1.0, 0.015)
    assert_covers(list(zip(m - stats.z95() * se, m + stats.z95() * se, strict=True)), 1.0, 0.015)


def test_bootstrap_regime_covers_a_known_mean():
    rng = np.random.default_rng(2)
    n = 60  # well below NORMAL_ABOVE: BCa
    assert n <= stats.NORMAL_ABOVE
    intervals = [stats.mean_ci(rng.gamma(4.0, 0.5, n)) for _ in range(600)]  # skewness 1
    assert_covers(intervals, 2.0, 0.025)  # 600 replicates: SE of the coverage 0.9 points


def test_normal_regime_covers_a_known_mean():
    rng = np.random.default_rng(3)
    n = stats.NORMAL_ABOVE + 1
    intervals = [stats.mean_ci(rng.lognormal(0.0, 1.0, n)) for _ in range(2000)]
    assert_covers(intervals, float(np.exp(0.5)), 0.015)  # skewness 6.2; SE 0.5 points


def test_normal_regime_covers_a_known_difference():
    rng = np.random.default_rng(4)
    intervals = [stats.diff_ci(rng.exponential(1.5, 6000), rng.gamma(2.0, 0.5, 7000), False)
                 for _ in range(1000)]
    assert_covers(intervals, 0.5, 0.02)


def test_normal_regime_covers_a_known_relative_change():
    rng = np.random.default_rng(5)
    unpaired, paired = [], []
    for _ in range(1000):
        base = rng.lognormal(0.0, 0.5, 6000)  # mean exp(0.125)
        unpaired.append(stats.change_ci(base, rng.gamma(4.0, 0.25, 6500), False))  # mean 1
        paired.append(stats.change_ci(base, base * rng.uniform(0.7, 1.1, base.size), True))
    assert_covers(unpaired, 100.0 * (1.0 / np.exp(0.125) - 1.0), 0.02)
    assert_covers(paired, -10.0, 0.02)  # E[b] / E[a] = E[uniform(0.7, 1.1)] = 0.9


def _scipy_bca(data, statistic, paired):
    n = max(len(d) for d in data)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sps.DegenerateDataWarning)
        res = sps.bootstrap(data, statistic, paired=paired, n_resamples=stats.N_RESAMPLES,
                            batch=max(1, stats.BATCH_VALUES // n), method="BCa",
                            vectorized=True, rng=np.random.default_rng(stats.BOOTSTRAP_SEED))
    return res.confidence_interval.low, res.confidence_interval.high


@pytest.mark.parametrize("n", [3, 17, 250])
def test_bootstrap_is_scipys_bca_draw_for_draw(n):
    rng = np.random.default_rng(n)
    x = stats.clean(rng.lognormal(0.0, 0.5, n))
    y = stats.clean(rng.lognormal(0.2, 0.5, n + 2))
    yp = stats.clean(x * rng.uniform(0.8, 1.1, n))

    def mean(a, axis=-1):
        return np.mean(a, axis=axis)

    def diff(a, b, axis=-1):
        return np.mean(a, axis=axis) - np.mean(b, axis=axis)

    def change(a, b, axis=-1):
        return 100.0 * (np.mean(b, axis=axis) - np.mean(a, axis=axis)) / np.mean(a, axis=axis)

    pairs = [(stats.mean_ci(x), _scipy_bca((x,), mean, False)),
             (stats.diff_ci(x, y, False), _scipy_bca((x, y), diff, False)),
             (stats.change_ci(x, y, False), _scipy_bca((x, y), change, False)),
             (stats.change_ci(x, yp, True), _scipy_bca((x, yp), change, True))]
    for ours, theirs in pairs:
        assert ours == pytest.approx(theirs, rel=1e-12, abs=1e-12)


def test_the_two_regimes_agree_where_they_meet():
    x = np.random.default_rng(6).lognormal(0.0, 0.5, stats.NORMAL_ABOVE)
    boot = stats.mean_ci(x)  # n == NORMAL_ABOVE: still the bootstrap
    normal = stats.mean_ci(np.append(x, np.mean(x)))  # one more value: normal theory
    width = boot[1] - boot[0]
    assert boot != normal
    assert normal == pytest.approx(boot, abs=0.03 * width)


def test_large_samples_give_the_same_numbers_twice():
    x = np.random.default_rng(7).gamma(2.0, 3.0, 20_000)
    y = x * 1.01 + 0.1
    for fn in (lambda: stats.mean_ci(x), lambda: stats.diff_ci(x, y, False),
               lambda: stats.change_ci(x, y, True), lambda: stats.change_ci(x, y, False)):
        assert fn() == fn()


def test_a12_by_ranks_is_the_pairwise_count():
    rng = np.random.default_rng(8)
    x, y = rng.integers(0, 6, 40).astype(float), rng.integers(1, 7, 55).astype(float)  # ties
    brute = ((x[:, None] > y[None, :]).sum() + 0.5 * (x[:, None] == y[None, :]).sum()) / (40 * 55)
    assert stats.a12(x, y) == pytest.approx(brute, rel=1e-12)
