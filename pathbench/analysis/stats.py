"""The statistics of a report: two-sample tests, Holm's correction, A12, 95% CIs of means.

Every function is deterministic: ties are decided on values rounded to ``DECIMALS``
places (a deterministic planner gives the same path in every trial, but its length may
differ in the last bits), and the bootstrap draws from a fixed seed.

Confidence intervals (of a mean, a difference of means, a relative change of means): the
BCa bootstrap (Efron and Tibshirani 1993, ch. 14) with N_RESAMPLES resamples while some
sample has at most NORMAL_ABOVE values; above that, where the bootstrap's cost (resamples
x values) would dominate a report and the central limit theorem has long taken over, the
normal-theory interval estimate +- 1.96 SE (the delta method for a relative change).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

DECIMALS = 9           # values equal to this many decimals are ties
N_RESAMPLES = 9999     # bootstrap resamples
BOOTSTRAP_SEED = 0
BATCH_VALUES = 2_000_000  # at most this many resampled values in memory at once
ALPHA_TAIL = 0.025     # each tail of a 95% interval
NORMAL_ABOVE = 5000    # every sample larger: the normal-theory interval (module docstring)


@functools.cache
def z95() -> float:
    """The normal quantile of a 95% interval, 1.95996... (scipy, imported when first used)."""
    from scipy import special

    return float(special.ndtri(1.0 - ALPHA_TAIL))


def clean(values: object) -> np.ndarray:
    """Finite values as a float array, rounded to DECIMALS places (see the module docstring)."""
    a = np.asarray(values, dtype=float).ravel()
    return np.round(a[np.isfinite(a)], DECIMALS)


@dataclass(frozen=True)
class TestResult:
    """A two-sample test: ``test`` is wilcoxon, mann-whitney, identical or none (no data)."""

    test: str
    statistic: float
    p: float
    n: int


def wilcoxon_paired(x: object, y: object) -> TestResult:
    """Wilcoxon signed-rank test of paired samples (two-sided; zero differences dropped).

    All differences zero: the samples are ``identical`` (p = 1), where scipy would warn.
    """
    d = clean(np.asarray(x, float) - np.asarray(y, float))
    if d.size == 0:
        return TestResult("none", math.nan, math.nan, 0)
    if not np.any(d):
        return TestResult("identical", math.nan, 1.0, int(d.size))
    from scipy import stats  # scipy.stats costs every pathbench start ~0.5 s: imported when used

    res = stats.wilcoxon(d, zero_method="wilcox", alternative="two-sided")
    return TestResult("wilcoxon", float(res.statistic), float(res.pvalue), int(d.size))


def mann_whitney(x: object, y: object) -> TestResult:
    """Mann-Whitney U test of independent samples (two-sided); ``identical`` when all values tie."""
    a, b = clean(x), clean(y)
    if a.size == 0 or b.size == 0:
        return TestResult("none", math.nan, math.nan, int(a.size + b.size))
    if np.all(np.concatenate([a, b]) == a[0]):
        return TestResult("identical", math.nan, 1.0, int(a.size + b.size))
    from scipy import stats

    res = stats.mannwhitneyu(a, b, alternative="two-sided")
    return TestResult("mann-whitney", float(res.statistic), float(res.pvalue), int(a.size + b.size))


def holm(pvalues: object) -> np.ndarray:
    """Holm's step-down adjusted p-values (same order as given; NaN stays NaN, not counted)."""
    p = np.asarray(pvalues, dtype=float)
    out = np.full(p.shape, math.nan)
    idx = np.flatnonzero(~np.isnan(p))
    m = idx.size
    running = 0.0
    for rank, i in enumerate(idx[np.argsort(p[idx], kind="stable")]):
        running = max(running, min(1.0, (m - rank) * p[i]))
        out[i] = running
    return out


def a12(x: object, y: object) -> float:
    """Vargha-Delaney A12 = P(X > Y) + P(X = Y) / 2 (0.5: no effect; below: x tends lower),
    from the midranks of x in the pooled sample: (R_x - m (m + 1) / 2) / (m n), O(N log N)."""
    a, b = clean(x), clean(y)
    if a.size == 0 or b.size == 0:
        return math.nan
    from scipy import stats

    rank_sum = float(np.sum(stats.rankdata(np.concatenate([a, b]))[: a.size]))
    return (rank_sum - a.size * (a.size + 1) / 2.0) / (a.size * b.size)


def a12_paired(x: object, y: object) -> float:
    """A12 for paired units: P(x_i > y_i) + P(x_i = y_i) / 2 over the pairs (NaN pairs dropped)."""
    d = clean(np.asarray(x, float) - np.asarray(y, float))
    if d.size == 0:
        return math.nan
    return float(((d > 0).sum() + 0.5 * (d == 0).sum()) / d.size)


def a12_magnitude(value: float) -> str:
    """Vargha and Delaney's (2000) thresholds on |A12 - 0.5|: negligible, small, medium, large."""
    if math.isnan(value):
        return ""
    d = abs(value - 0.5)
    return "negligible" if d < 0.06 else "small" if d < 0.14 else "medium" if d < 0.21 else "large"


def _resampled_means(data: tuple[np.ndarray, ...], paired: bool) -> list[np.ndarray]:
    """Each sample's mean in N_RESAMPLES bootstrap resamples, drawn in batches of at most
    BATCH_VALUES values from a generator seeded with BOOTSTRAP_SEED (``paired``: one index
    draw for all samples). The draws are scipy.stats.bootstrap's, in its order."""
    rng = np.random.default_rng(BOOTSTRAP_SEED)
    n = max(len(d) for d in data)
    batch = max(1, BATCH_VALUES // n)
    out: list[list[np.ndarray]] = [[] for _ in data]
    for k in range(0, N_RESAMPLES, batch):
        b = min(batch, N_RESAMPLES - k)  # resamples in this batch
        if paired:
            i = rng.integers(0, n, (b, n))
            for j, d in enumerate(data):
                out[j].append(np.mean(d[i], axis=-1))
        else:
            for j, d in enumerate(data):
                out[j].append(np.mean(d[rng.integers(0, len(d), (b, len(d)))], axis=-1))
    return [np.concatenate(m) for m in out]


def _jackknife_means(data: tuple[np.ndarray, ...], paired: bool) -> list[list[np.ndarray]]:
    """Leave-one-out means, in closed form, O(n): for each left-out group (every sample in
    turn; all samples together when ``paired``), every sample's mean without value i."""
    def without(d: np.ndarray) -> np.ndarray:
        return (np.sum(d) - d) / (len(d) - 1)

    means = [np.full(1, np.mean(d)) for d in data]
    if paired:
        return [[without(d) for d in data]]
    return [[without(d) if j == k else means[j] for j, d in enumerate(data)]
            for k in range(len(data))]


def _bca_levels(theta: float, theta_b: np.ndarray, theta_jack: list[np.ndarray]
                ) -> tuple[float, float]:
    """BCa's quantile levels of the bootstrap distribution for a 95% interval (Efron and
    Tibshirani 1993, eqs 14.9-14.15; the acceleration summed over the samples, as scipy)."""
    from scipy import special

    below = np.count_nonzero(theta_b < theta) + np.count_nonzero(theta_b <= theta)
    z0 = special.ndtri(below / (2 * theta_b.size))
    num = den = 0.0
    for t in theta_jack:
        u = (t.size - 1) * (np.mean(t) - t)
        num += np.sum(u ** 3) / t.size ** 3
        den += np.sum(u ** 2) / t.size ** 2
    accel = num / (6 * den ** 1.5) if den > 0 else math.nan
    z = special.ndtri(ALPHA_TAIL)
    levels = [special.ndtr(z0 + (z0 + q) / (1 - accel * (z0 + q))) for q in (z, -z)]
    return float(levels[0]), float(levels[1])


def _bootstrap(data: tuple[np.ndarray, ...], of_means: Callable[..., np.ndarray],
               paired: bool) -> tuple[float, float]:
    """Seeded BCa bootstrap 95% CI of ``of_means`` (a function of the samples' means);
    the percentile interval of the same resamples where BCa is undefined (near-total ties)."""
    theta = float(of_means(*[np.mean(d) for d in data]))
    with np.errstate(divide="ignore", invalid="ignore"):
        theta_b = of_means(*_resampled_means(data, paired))
        theta_jack = [of_means(*group) for group in _jackknife_means(data, paired)]
        levels = _bca_levels(theta, theta_b, theta_jack)
    if not all(0.0 <= v <= 1.0 for v in levels):  # NaN: BCa undefined
        levels = (ALPHA_TAIL, 1.0 - ALPHA_TAIL)
    low, high = np.quantile(theta_b, levels)
    return float(low), float(high)


def _normal(theta: float, se: float) -> tuple[float, float]:
    return theta - z95() * se, theta + z95() * se


def _large(*samples: np.ndarray) -> bool:
    """Every sample has more than NORMAL_ABOVE values: the normal-theory interval."""
    return min(s.size for s in samples) > NORMAL_ABOVE


def _var_of_mean(a: np.ndarray) -> float:
    return float(np.var(a, ddof=1)) / a.size


def mean_ci(values: object) -> tuple[float, float]:
    """95% CI of the mean (module docstring: BCa bootstrap, or mean +- 1.96 s / sqrt(n) above
    NORMAL_ABOVE values); the value itself when all values tie; NaN if n < 2."""
    a = clean(values)
    if a.size < 2:
        return math.nan, math.nan
    if np.all(a == a[0]):
        return float(a[0]), float(a[0])
    if _large(a):
        return _normal(float(np.mean(a)), math.sqrt(_var_of_mean(a)))
    return _bootstrap((a,), lambda m: m, paired=False)


def diff_ci(x: object, y: object, paired: bool) -> tuple[float, float]:
    """95% CI of mean(x) - mean(y); ``paired``: the CI of the mean difference of the pairs.
    Unpaired, above NORMAL_ABOVE values each: diff +- 1.96 sqrt(s_x^2 / n_x + s_y^2 / n_y)."""
    if paired:
        return mean_ci(clean(np.asarray(x, float) - np.asarray(y, float)))
    a, b = clean(x), clean(y)
    if a.size < 2 or b.size < 2:
        return math.nan, math.nan
    if np.all(np.concatenate([a, b]) == a[0]):
        return 0.0, 0.0
    if np.all(a == a[0]) and np.all(b == b[0]):
        return float(a[0] - b[0]), float(a[0] - b[0])
    if _large(a, b):
        return _normal(float(np.mean(a) - np.mean(b)),
                       math.sqrt(_var_of_mean(a) + _var_of_mean(b)))
    return _bootstrap((a, b), lambda ma, mb: ma - mb, paired=False)


def _relative_change(base: np.ndarray, proposed: np.ndarray) -> np.ndarray:
    return 100.0 * (proposed - base) / base


def _change_se(a: np.ndarray, b: np.ndarray, paired: bool) -> float:
    """Delta-method SE of 100 (mean(b) / mean(a) - 1): with R = mean(b) / mean(a), 100 /
    |mean(a)| times the SE of mean(b) - R mean(a) (paired: the SD of b_i - R a_i over sqrt(n))."""
    ratio = float(np.mean(b) / np.mean(a))
    if paired:
        var = _var_of_mean(b - ratio * a)
    else:
        var = _var_of_mean(b) + ratio ** 2 * _var_of_mean(a)
    return 100.0 * math.sqrt(var) / abs(float(np.mean(a)))


def change_ci(baseline: object, proposed: object, paired: bool) -> tuple[float, float]:
    """95% CI of the relative change of the mean, 100 (mean(proposed) - mean(baseline)) /
    mean(baseline), in %; ``paired`` resamples the pairs together (above NORMAL_ABOVE values
    each: the change +- 1.96 times its delta-method SE, :func:`_change_se`)."""
    a, b = np.asarray(baseline, float), np.asarray(proposed, float)
    if paired:
        keep = np.isfinite(a) & np.isfinite(b)
        a, b = a[keep], b[keep]
    else:
        a, b = clean(a), clean(b)
    if a.size < 2 or b.size < 2 or np.mean(a) == 0:
        return math.nan, math.nan
    if np.all(a == a[0]) and np.all(b == b[0]):
        change = float(100.0 * (b[0] - a[0]) / a[0])
        return change, change
    if _large(a, b):
        return _normal(float(_relative_change(np.mean(a), np.mean(b))), _change_se(a, b, paired))
    return _bootstrap((a, b), _relative_change, paired=paired)
