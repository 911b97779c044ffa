"""Monte Carlo of the critical speed (``bogie_rs.uncertainty``): the documented sampling
order, determinism and independence of threads and chunks, quantiles and probabilities
against independent computations, a case with a known answer, and refusals."""

from __future__ import annotations

import math
import os
import subprocess
import sys
import textwrap
from pathlib import Path

import numpy as np
import pytest
from rounding import gamma

import bogie_rs as br
from bogie_rs import BogieParams

P = BogieParams()
SCATTER = {
    "mu_y": ("normal", P.mu_y, 0.1 * P.mu_y),
    "k_x": ("normal", P.k_x, 0.1 * P.k_x),  # given out of canonical order on purpose
    "k_y": ("lognormal", P.k_y, 0.1),
}


def test_samples_follow_the_documented_order() -> None:
    """One default_rng(seed); parameters in canonical order (k_x, k_y, ..., mu_y), n each."""
    mc = br.monte_carlo(P, SCATTER, 300, seed=7)
    rng = np.random.default_rng(7)
    kx = rng.normal(P.k_x, 0.1 * P.k_x, 300)
    ky = rng.lognormal(math.log(P.k_y), 0.1, 300)
    mu_y = rng.normal(P.mu_y, 0.1 * P.mu_y, 300)
    assert list(mc.samples) == ["k_x", "k_y", "mu_y"]
    np.testing.assert_array_equal(mc.samples["k_x"], kx)
    np.testing.assert_array_equal(mc.samples["k_y"], ky)
    np.testing.assert_array_equal(mc.samples["mu_y"], mu_y)
    # each V_cr is the pointwise critical speed of its sample, bitwise
    for i in (0, 1, 150, 299):
        q = P.replace(k_x=kx[i], k_y=ky[i], mu_y=mu_y[i])
        assert mc.vcr[i] == br.critical_speed(q)
        assert mc.sample_params(i) == q


def test_deterministic_for_a_seed_and_different_for_another() -> None:
    a = br.monte_carlo(P, SCATTER, 500, seed=3)
    b = br.monte_carlo(P, dict(reversed(list(SCATTER.items()))), 500, seed=3)
    c = br.monte_carlo(P, SCATTER, 500, seed=4)
    np.testing.assert_array_equal(a.vcr.view(np.uint64), b.vcr.view(np.uint64))
    assert not np.array_equal(a.vcr, c.vcr)
    assert not a.vcr.flags.writeable and not a.samples["k_x"].flags.writeable


def test_many_chunks_equal_pointwise() -> None:
    """3000 samples run in several chunks (the first is 256): every V_cr is the pointwise
    critical speed, so the chunking cannot change the result."""
    mc = br.monte_carlo(P, {"k_y": ("uniform", 1e5, 5e6)}, 3000, seed=11, progress=False)
    expected = br.critical_speeds([P.replace(k_y=v) for v in mc.samples["k_y"]])
    np.testing.assert_array_equal(mc.vcr.view(np.uint64), expected.view(np.uint64))


THREAD_SCRIPT = textwrap.dedent(
    """
    import sys
    import numpy as np
    import bogie_rs as br
    p = br.BogieParams()
    mc = br.monte_carlo(p, {"k_x": ("uniform", 1e5, 1e7), "c_y": ("normal", 1e4, 1e3)},
                        2000, seed=5, progress=False)
    np.save(sys.argv[1], mc.vcr)
    """
)


def test_independent_of_the_thread_count(tmp_path: Path) -> None:
    runs = []
    for n in (1, 2):
        out = tmp_path / f"vcr_{n}.npy"
        done = subprocess.run(
            [sys.executable, "-c", THREAD_SCRIPT, str(out)],
            env={**os.environ, "RAYON_NUM_THREADS": str(n)},
            capture_output=True,
            text=True,
            timeout=120,
            check=False,
        )
        assert done.returncode == 0, done.stderr
        runs.append(np.load(out))
    np.testing.assert_array_equal(runs[0].view(np.uint64), runs[1].view(np.uint64))


def test_quantiles_match_numpy_on_finite_samples() -> None:
    mc = br.monte_carlo(P, SCATTER, 1000, seed=2)
    assert np.all(np.isfinite(mc.vcr))
    q = np.array([0.0, 0.01, 0.1, 0.25, 0.5, 0.75, 0.9, 0.99, 1.0])
    np.testing.assert_array_equal(mc.quantiles(q), np.quantile(mc.vcr, q))
    assert mc.quantiles(0.5) == float(np.median(mc.vcr))
    assert isinstance(mc.quantiles(0.5), float)


def _type7(sorted_values: list[float], q: float) -> float:
    """Hyndman-Fan type 7 quantile of sorted values, written out (inf stays inf)."""
    h = (len(sorted_values) - 1) * q
    lo = math.floor(h)
    if h == lo:
        return sorted_values[lo]
    a, b = sorted_values[lo], sorted_values[lo + 1]
    return math.inf if math.isinf(b) else a + (h - lo) * (b - a)


def test_quantiles_with_samples_stable_up_to_v_max() -> None:
    """k_x up to 2e7 N/m: the stiffest samples are stable up to v_max (V_cr = inf)."""
    mc = br.monte_carlo(P, {"k_x": ("uniform", 1e6, 2e7)}, 401, seed=9, v_max=150.0)
    n_inf = int(np.isinf(mc.vcr).sum())
    assert 50 < n_inf < 350, n_inf
    s = sorted(mc.vcr.tolist())
    for q in np.linspace(0.0, 1.0, 41):
        got, want = mc.quantiles(q), _type7(s, float(q))
        # a + g (b - a) (or its equivalent) on the two neighbouring order statistics: four
        # roundings of terms no larger than the larger neighbour, on either side
        k = min(int((len(s) - 1) * q), len(s) - 2)
        terms = max(abs(s[k]), abs(s[k + 1])) if math.isfinite(s[k + 1]) else abs(s[k])
        close = abs(got - want) <= 2 * gamma(4) * terms
        assert close or got == want == math.inf, (q, got, want)
    assert mc.quantiles(1.0) == math.inf and math.isfinite(mc.quantiles(0.0))


def test_probability_below_matches_an_independent_count() -> None:
    scipy_stats = pytest.importorskip("scipy.stats")
    mc = br.monte_carlo(P, SCATTER, 2000, seed=8)
    for v in (50.0, 56.0, 59.0, 62.0, 300.0):
        pr = mc.probability_below(v)
        count = sum(1 for x in mc.vcr.tolist() if x < v)
        assert pr.count == count and pr.n == 2000 and pr.estimate == count / 2000
        ci = scipy_stats.binomtest(count, 2000).proportion_ci(0.95, method="wilson")
        # Wilson's formula in another order: about 16 roundings of terms below 4 in size
        # (p, z^2 / 2n, z sqrt(...), the division by 1 + z^2 / n); z from two normal
        # quantile functions, each within a few ulps
        assert pr.low == pytest.approx(ci.low, rel=0, abs=2 * gamma(16) * 4)
        assert pr.high == pytest.approx(ci.high, rel=0, abs=2 * gamma(16) * 4)
        assert pr.low <= pr.estimate <= pr.high
    assert mc.probability_below(50.0).count == 0  # default +-10 %: far from 50 m/s
    assert mc.probability_below(300.0).count == 2000
    pr99 = mc.probability_below(59.0, confidence=0.99)
    pr95 = mc.probability_below(59.0)
    assert pr99.low < pr95.low and pr99.high > pr95.high


def test_monotone_parameter_quantiles_are_vcr_at_parameter_quantiles() -> None:
    """V_cr increases with k_x (over 1e5-5e6 N/m), so the V_cr samples are ordered like
    the k_x samples: each order statistic of V_cr is V_cr at the same order statistic of
    k_x, and P(V_cr <= V_cr(k_x quantile q)) = q for the distribution itself."""
    lo, hi = 2e5, 2e6
    grid = np.linspace(lo, hi, 400)
    along = br.critical_speeds([P.replace(k_x=k) for k in grid])
    assert np.all(np.diff(along) > 0)  # monotone on the whole range
    n = 2001  # (n - 1) q is an integer for these q: the quantile is an order statistic
    mc = br.monte_carlo(P, {"k_x": ("uniform", lo, hi)}, n, seed=21)
    for q in (0.05, 0.25, 0.5, 0.75, 0.95):
        kx_q = float(np.quantile(mc.samples["k_x"], q))
        assert mc.quantiles(q) == br.critical_speed(P.replace(k_x=kx_q))
        # against the population: the fraction below V_cr(lo + q (hi - lo)) is q up to
        # the Dvoretzky-Kiefer-Wolfowitz bound at 1e-6 (sqrt(ln(2/alpha) / 2n))
        v_q = br.critical_speed(P.replace(k_x=lo + q * (hi - lo)))
        eps = math.sqrt(math.log(2 / 1e-6) / (2 * n))
        assert abs(mc.probability_below(v_q).estimate - q) < eps


def test_scipy_like_distribution_objects() -> None:
    scipy_stats = pytest.importorskip("scipy.stats")
    named = br.monte_carlo(P, {"c_y": ("normal", 1e4, 1e3)}, 200, seed=1)
    frozen = br.monte_carlo(P, {"c_y": scipy_stats.norm(1e4, 1e3)}, 200, seed=1)
    # loc + scale z from the same standard normal draws: two roundings of terms up to
    # 1e4 + 1e3 |z| (|z| < 6), on either side
    scale = 1e4 + 1e3 * np.abs((named.samples["c_y"] - 1e4) / 1e3)
    np.testing.assert_allclose(
        frozen.samples["c_y"], named.samples["c_y"], rtol=0, atol=2 * gamma(2) * scale.max()
    )
    tri = br.monte_carlo(P, {"c_y": scipy_stats.triang(0.5, loc=5e3, scale=1e4)}, 50, seed=1)
    assert np.all((tri.samples["c_y"] >= 5e3) & (tri.samples["c_y"] <= 1.5e4))
    assert "norm" in frozen.summary() or "rv_" in frozen.summary()


def test_out_of_domain_refused_or_resampled() -> None:
    wide = {"k_s": ("normal", 1e5, 1e5)}  # about 16 % of the draws are negative
    with pytest.raises(ValueError, match=r"distributions\['k_s'\] gave sample \d+ = -"):
        br.monte_carlo(P, wide, 200, seed=0)
    mc = br.monte_carlo(P, wide, 2000, seed=0, out_of_domain="resample")
    assert np.all(mc.samples["k_s"] >= 0.0)
    assert 200 < mc.resampled["k_s"] < 500, mc.resampled
    assert "redrawn" in mc.summary()
    # the valid draws of the first pass are kept in place
    first = np.random.default_rng(0).normal(1e5, 1e5, 2000)
    keep = first >= 0
    np.testing.assert_array_equal(mc.samples["k_s"][keep], first[keep])
    # nu's range is [0, 0.5)
    with pytest.raises(ValueError, match=r"allowed values of nu \(finite and in \[0, 0\.5\)"):
        br.monte_carlo(P, {"nu": ("uniform", 0.4, 0.6)}, 100, seed=0)
    with pytest.raises(ValueError, match=r"still outside .* after 100 rounds"):
        br.monte_carlo(P, {"k_x": ("uniform", -2.0, -1.0)}, 10, seed=0, out_of_domain="resample")


def test_a_failing_sample_is_named() -> None:
    # No stiffness in some modes: a zero eigenvalue triple at every speed makes the Hopf
    # pencil singular at every shift (docs/errors.md), whatever the sampled mass.
    jordan = br.BogieParams(
        **dict.fromkeys(("k_x", "k_y", "c_x", "c_s", "K_b", "s_a", "delta0"), 0.0)
    )
    with pytest.raises(
        br.ConvergenceError,
        match=r"monte_carlo sample 0 \(m_f=1\d{3}\.\d+\): finding a regular shift",
    ):
        br.monte_carlo(jordan, {"m_f": ("uniform", 1000.0, 2000.0)}, 3, seed=0)


def test_summary_and_pandas() -> None:
    mc = br.monte_carlo(P, SCATTER, 100, seed=1)
    text = mc.summary()
    assert "100 samples, seed 1" in text and "k_x    ~ normal(mean=500000, sd=50000) [N/m]" in text
    assert "50% " in text
    df = mc.to_pandas()
    assert list(df.columns) == ["k_x", "k_y", "mu_y", "vcr_m_s"] and len(df) == 100
    np.testing.assert_array_equal(df["vcr_m_s"].to_numpy(), mc.vcr)


@pytest.mark.parametrize(
    ("kwargs", "exc", "match"),
    [
        ({"n": 0}, ValueError, r"n = 0 is invalid: it must be an integer in \[1, "),
        ({"n": 2.5}, TypeError, r"n must be an integer, got 2\.5"),
        ({"seed": -1}, TypeError, r"seed must be an integer >= 0, got -1"),
        ({"seed": None}, TypeError, r"seed must be an integer >= 0, got None"),
        ({"distributions": {}}, ValueError, r"distributions must name at least one parameter"),
        ({"distributions": {"kx": ("normal", 1.0, 1.0)}}, ValueError, r"did you mean 'k_x'"),
        ({"distributions": {"k_x": ("gauss", 1.0, 1.0)}}, ValueError,
         r"unknown distribution 'gauss'; known: 'normal'"),
        ({"distributions": {"k_x": ("normal", 1.0)}}, ValueError,
         r"'normal' takes 2 numbers \(mean, sd\), got 1"),
        ({"distributions": {"k_x": ("normal", 1.0, -1.0)}}, ValueError, r"sd must be >= 0"),
        ({"distributions": {"k_x": ("uniform", 2.0, 1.0)}}, ValueError, r"lo must be < hi"),
        ({"distributions": {"k_x": 3.0}}, TypeError, r"must be a tuple like \('normal'"),
        ({"out_of_domain": "clip"}, ValueError, r"out_of_domain = 'clip' is invalid"),
        ({"v_max": 0.0}, ValueError, r"v_max = 0\.0 is invalid"),
    ],
)  # fmt: skip
def test_refusals(kwargs: dict[str, object], exc: type[Exception], match: str) -> None:
    args: dict[str, object] = {"distributions": SCATTER, "n": 10, "seed": 0, **kwargs}
    with pytest.raises(exc, match=match):
        br.monte_carlo(P, **args)  # type: ignore[arg-type]


def test_result_method_refusals() -> None:
    mc = br.monte_carlo(P, SCATTER, 10, seed=0, v_max=100.0)
    with pytest.raises(ValueError, match=r"v = 150\.0 is invalid: it must be <= v_max = 100\.0"):
        mc.probability_below(150.0)
    with pytest.raises(ValueError, match=r"confidence = 1\.0 is invalid: it must be in \(0, 1\)"):
        mc.probability_below(50.0, confidence=1.0)
    with pytest.raises(ValueError, match=r"q = 1\.5 is invalid: quantile levels must be in"):
        mc.quantiles([0.5, 1.5])
