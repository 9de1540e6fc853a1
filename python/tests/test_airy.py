"""glare.airy_ai against the committed mpmath table (references/airy/airy_mpmath.json), and
glare.airy against the Debye term of the same order (glare.debye, itself checked against mpmath)."""
import json
import math

import numpy as np
import pytest

import glare

WATER = 1.3317


@pytest.fixture(scope="module")
def airy_table(root):
    with open(root / "references" / "airy" / "airy_mpmath.json") as f:
        return json.load(f)


def test_airy_function_matches_mpmath(airy_table):
    pts = np.array(airy_table["points"])
    x, ai_ref, aip_ref = pts[:, 0], pts[:, 1], pts[:, 2]
    ai, aip = glare.airy_ai(x)
    assert ai.shape == x.shape and ai.dtype == np.float64 and aip.shape == x.shape
    # relative on the decaying side, in units of the envelope |x|^∓1/4/√π where Ai oscillates,
    # plus the phase conditioning ε·(2/3)|x|^3/2 of a double x (as tests/airy_function.rs)
    neg = x < 0
    ax = np.where(neg, np.abs(x), 1.0)
    env_ai = np.where(neg, np.minimum(ax**-0.25, 1.0) / math.sqrt(math.pi), 0.0)
    env_aip = np.where(neg, np.maximum(ax**0.25, 0.5) / math.sqrt(math.pi), 0.0)
    cond = np.where(neg, 4 * np.finfo(float).eps * 2 / 3 * np.abs(x) ** 1.5, 0.0)
    tiny = np.finfo(float).tiny
    e_ai = np.abs(ai - ai_ref) / np.maximum(np.abs(ai_ref), np.maximum(env_ai, tiny)) - cond
    e_aip = np.abs(aip - aip_ref) / np.maximum(np.abs(aip_ref), np.maximum(env_aip, tiny)) - cond
    assert e_ai.max() < 5e-14 and e_aip.max() < 5e-14, (e_ai.max(), e_aip.max())
    # the zeros: Ai(a_k) = 0, Ai'(a'_k) = 0
    a = np.array([z["a"] for z in airy_table["zeros"]])
    ap = np.array([z["a_prime"] for z in airy_table["zeros"]])
    assert np.abs(glare.airy_ai(a)[0]).max() < 1e-13
    assert np.abs(glare.airy_ai(ap)[1]).max() < 1e-13
    # a scalar gives floats
    ai0, aip0 = glare.airy_ai(0.0)
    assert isinstance(ai0, float) and abs(ai0 - 0.3550280538878172) < 1e-15
    assert abs(aip0 + 0.2588194037928068) < 1e-15


def test_airy_rainbow_shift_and_shapes():
    # Airy shift of the primary bow: +0.2143° at x = 1e4 (tests/airy.rs), exactly ∝ x^(−2/3)
    r = glare.airy(2, WATER, 1e4, 140.0)
    assert isinstance(r.s1, complex) and isinstance(r.z, float)
    assert abs(r.rainbow_deg - glare.rainbow(2, index=WATER).theta_deg) < 1e-12
    assert abs(r.shift_deg - 0.2143) < 5e-4
    far = glare.airy(2, WATER, 2.5e5, 140.0)
    assert abs(r.shift_deg / far.shift_deg - 25 ** (2 / 3)) < 1e-9 * r.shift_deg / far.shift_deg
    peak = r.maxima[0]
    assert peak["k"] == 1 and abs(peak["theta_deg"] - (r.rainbow_deg + r.shift_deg)) < 1e-9
    # supernumeraries on the lit side (θ > θ_r for the primary bow), spaced ever closer
    thetas = [mx["theta_deg"] for mx in r.maxima]
    assert len(thetas) == 3 and thetas[0] < thetas[1] < thetas[2]
    assert thetas[2] - thetas[1] < thetas[1] - thetas[0]
    angles = np.linspace(136.0, 142.0, 60).reshape(3, 20)
    r = glare.airy(2, WATER, 1e4, angles, maxima=5)
    for key in ("angles_deg", "z", "error_par", "error_perp"):
        a = getattr(r, key)
        assert a.shape == (3, 20) and a.dtype == np.float64, key
    for key in ("s1", "s2", "s1_corrected", "s2_corrected"):
        a = getattr(r, key)
        assert a.shape == (3, 20) and a.dtype == np.complex128, key
    assert len(r.maxima) == 5 and "Airy" in r.model
    # lit side z < 0 lies at θ > θ_r for p = 2
    assert np.all((r.z < 0) == (r.angles_deg > r.rainbow_deg))


def test_airy_against_debye_within_its_error_estimate():
    x = 1e4
    r0 = glare.airy(2, WATER, x, 140.0)
    angles = np.linspace(r0.rainbow_deg - 0.4, r0.rainbow_deg + 2.0, 241)
    r = glare.airy(2, WATER, x, angles)
    d = glare.debye(x, WATER, angles, orders=2)
    peak = r.maxima[0]
    near = np.abs(r.z) <= 4.0
    for airy_s, debye_s, est, peak_i in (
        (r.s1, d.s1, r.error_perp, peak["intensity_perp"]),
        (r.s2, d.s2, r.error_par, peak["intensity_par"]),
    ):
        measured = np.abs(np.abs(airy_s) ** 2 - np.abs(debye_s) ** 2) / peak_i
        assert np.all(measured[near] <= est[near]), (measured[near] / est[near]).max()
    # ⊥ (far from Brewster) agrees to a few per cent at the peak, phase included
    i = np.argmin(np.abs(angles - peak["theta_deg"]))
    assert abs(r.s1[i] - d.s1[i]) < 0.05 * abs(d.s1[i])
    # the corrected form is much closer to Debye within |z| ≤ 2 (tests/airy.rs)
    bow = np.abs(r.z) <= 2.0
    plain = np.abs(np.abs(r.s1) ** 2 - np.abs(d.s1) ** 2)[bow].max()
    corrected = np.abs(np.abs(r.s1_corrected) ** 2 - np.abs(d.s1) ** 2)[bow].max()
    assert corrected < 0.05 * plain and corrected < 1e-3 * peak["intensity_perp"]


@pytest.mark.parametrize(
    "args, field",
    [
        ((1, WATER, 1e4, 140.0), "p"),  # p < 2: no rainbow ray
        ((2, 0.75, 1e4, 140.0), "m"),  # a bubble
        ((2, 2.5, 1e4, 140.0), "m"),  # m ≥ p
        ((2, WATER, 1.0, 140.0), "x"),  # Airy theory needs x ≫ 1
        ((2, WATER, 1e4, 200.0), "angles_deg"),
    ],
)
def test_airy_bad_input(args, field):
    with pytest.raises(glare.GlareError) as e:
        glare.airy(*args)
    assert field in str(e.value)
    assert isinstance(e.value, ValueError)


def test_airy_ai_bad_input():
    with pytest.raises(glare.GlareError, match="x"):
        glare.airy_ai(np.array([0.0, np.nan]))
    with pytest.raises(TypeError):
        glare.airy_ai("1.0")
