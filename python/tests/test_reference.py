"""glare.mie and glare.efficiencies against the committed mpmath reference data
(references/mie/mpmath.json: 220 cases, 11 m × 20 x from 1e-6 to 1e5, 19 angles each)."""
import numpy as np
import pytest

import glare


def _c(pairs):
    a = np.asarray(pairs, dtype=float)
    return a[:, 0] + 1j * a[:, 1]


def _rel(a, b):
    return abs(a - b) / abs(b) if b != 0 else abs(a)


# The library's documented accuracy (src/mie/mod.rs, tests/mie_reference.rs): ≤ 2e-13 of max|S|
# and 1e-13 relative in the Q's (Q_back 7.1e-12) up to x = 2e4; ~6e-13 / 1.2e-12 (Q_back 8.7e-11)
# at x = 1e5. The bounds here leave a factor of a few for the binding's own path.
def _bounds(x):
    return (1e-12, 1e-12, 5e-11) if x <= 2e4 else (3e-12, 5e-12, 3e-10)


def test_every_case_mie(mpmath_cases):
    assert len(mpmath_cases) == 220
    worst = 0.0
    for case in mpmath_cases:
        x = case["x"]
        m = complex(*case["m"])
        s_tol, q_tol, qback_tol = _bounds(x)
        r = glare.mie(x, m, np.array(case["angles_deg"]))
        s1_ref, s2_ref = _c(case["s1"]), _c(case["s2"])
        scale = max(np.abs(s1_ref).max(), np.abs(s2_ref).max())
        err = max(np.abs(r.s1 - s1_ref).max(), np.abs(r.s2 - s2_ref).max()) / scale
        worst = max(worst, err)
        assert err <= s_tol, (case["id"], err)
        for key in ("qext", "qsca"):
            assert _rel(getattr(r, key), case[key]) <= q_tol, (case["id"], key)
        assert _rel(r.qback, case["qback"]) <= qback_tol, (case["id"], "qback")
        # Q_abs and g: absolute against the scale of Q_ext (they can be ~0 by cancellation)
        assert abs(r.qabs - case["qabs"]) <= q_tol * max(case["qext"], 1e-300) + 1e-300, case["id"]
        assert abs(r.g - case["g"]) <= 1e-11 * max(abs(case["g"]), 1e-300) + 1e-12, case["id"]
        assert 0.0 <= r.error_estimate < 1e-9, case["id"]
    assert worst > 0.0  # the comparison really compared numbers


def test_efficiencies_vectorised_against_reference(mpmath_cases):
    by_m = {}
    for case in mpmath_cases:
        by_m.setdefault(tuple(case["m"]), []).append(case)
    assert len(by_m) == 11
    for m_pair, cases in by_m.items():
        xs = np.array([c["x"] for c in cases])
        q = glare.efficiencies(xs, complex(*m_pair))
        assert q.qext.shape == xs.shape and q.qext.dtype == np.float64
        for i, c in enumerate(cases):
            _, q_tol, qback_tol = _bounds(c["x"])
            assert _rel(q.qext[i], c["qext"]) <= q_tol, c["id"]
            assert _rel(q.qsca[i], c["qsca"]) <= q_tol, c["id"]
            assert _rel(q.qback[i], c["qback"]) <= qback_tol, c["id"]


def test_efficiencies_equal_mie_bit_for_bit():
    # sphere_efficiencies is documented bit-identical to efficiencies(coefficients(...))
    xs = np.array([0.3, 7.0, 123.4, 2500.0])
    m = 1.3317 + 1e-8j
    q = glare.efficiencies(xs, m)
    for i, x in enumerate(xs):
        r = glare.mie(x, m, 0.0)
        assert q.qext[i] == r.qext and q.qsca[i] == r.qsca and q.g[i] == r.g


@pytest.mark.parametrize("x", [9942.0])
def test_paper_drop_readme_numbers(x):
    # the README's worked example (glare mie --x 9942 --m 1.3317+1e-8i)
    r = glare.mie(x, 1.3317 + 1e-8j, [0.0, 90.0, 137.7, 180.0])
    assert r.terms == 10109 and r.wiscombe_terms == 10031
    assert abs(r.qext - 2.005172470544) < 1e-12
    assert abs(r.qback - 6.898935535857e-1) < 1e-12
    assert abs(r.s1[0] - (4.9549e7 + 1.5788e5j)) < 1e3
