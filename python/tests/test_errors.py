"""Bad input raises glare.GlareError (a ValueError) with the library's message naming the field,
the value and what is allowed; wrong types raise TypeError. Never a NaN, never a crash."""
import numpy as np
import pytest

import glare


def test_glare_error_is_a_value_error():
    assert issubclass(glare.GlareError, ValueError)


@pytest.mark.parametrize(
    "call, words",
    [
        (lambda: glare.mie(-1.0, 1.33, 90.0), ["x", "-1"]),
        (lambda: glare.mie(2e6, 1.33, 90.0), ["x", "2000000"]),
        (lambda: glare.mie(10.0, 1.33 - 0.1j, 90.0), ["m"]),
        (lambda: glare.mie(10.0, 1.33, 190.0), ["angle", "190", "[0, 180]"]),
        (lambda: glare.mie(10.0, 1.33, []), ["angles", "at least one"]),
        (lambda: glare.mie(10.0, 1.33, np.nan), ["angle", "NaN"]),
        (lambda: glare.mie(10.0, 1.33, 90.0, terms=0), ["terms", "at least 1"]),
        (lambda: glare.mie(10.0, 1.33, 90.0, terms=5, wiscombe=True), ["terms", "at most one"]),
        (lambda: glare.mie(10.0, 1.33, 90.0, tolerance=-1.0), ["tolerance", "-1"]),
        (lambda: glare.efficiencies(np.array([1.0, -2.0]), 1.33), ["x", "-2"]),
        (lambda: glare.efficiencies(np.ones(3), np.ones(2)), ["x, m", "broadcast"]),
        (lambda: glare.index("water", 50.0), ["water-iapws", "wavelength_nm", "50"]),
        (lambda: glare.index("water", 632.0, temperature_c=150.0), ["temperature", "150"]),
        (lambda: glare.index("unobtainium", 632.0), ["medium", "unobtainium", "one of"]),
        (lambda: glare.index("water", -632.0), ["wavelength_nm", "-632"]),
        (lambda: glare.sphere(0.0, 632.0), ["diameter_mm", "0"]),
        (lambda: glare.orders(200.0, 632.0), ["theta_deg", "200"]),
        (lambda: glare.orders(100.0), ["wavelength_nm", "index"]),
        (lambda: glare.orders(100.0, 632.0, index=1.33), ["index", "not both"]),
        (lambda: glare.orders(100.0, index=1.0), ["index", "≠ 1"]),
        (lambda: glare.orders(100.0, 632.0, pmax=500), ["pmax", "500"]),
        (lambda: glare.orders(100.0, 632.0, threshold=2.0), ["threshold", "2"]),
        (lambda: glare.orders(100.0, 632.0, elevation_deg=95.0), ["elevation_deg", "95"]),
        (lambda: glare.orders(100.0, 632.0, side="up"), ["side", "up", "right or left"]),
        (lambda: glare.rainbow(1, 632.0), ["p", "rainbow"]),
        (lambda: glare.rainbow(2, index=0.75), ["p", "1 < m < p"]),
        (lambda: glare.rainbow(-2, 632.0), ["p", "-2"]),
        (lambda: glare.rainbows(np.array([500.0, 600.0])), ["one wavelength"]),
        (lambda: glare.debye(100.0, 1.33, 90.0, [0, 5000]), ["orders", "5000"]),
        (lambda: glare.debye(100.0, 1.33, 90.0, []), ["orders", "at least one"]),
        (lambda: glare.image(125.0, 1000.0, 1.33, 95.0), ["half_aperture_deg", "95"]),
        (lambda: glare.image(195.0, 1000.0, 1.33, 3.6), ["theta0_deg", "195"]),
        (lambda: glare.image(125.0, 1000.0, 1.33, 3.6, [0.2, 0.1]), ["w[1]", "increasing"]),
        (lambda: glare.image(125.0, 1000.0, 1.33, 3.6, orders="some"), ["orders", "all"]),
        (lambda: glare.image(125.0, 1000.0, 1.33, 3.6, aperture_mm=10.0), ["lens", "several"]),
        (lambda: glare.image(125.0, 1000.0, 1.33, aperture_mm=10.0), ["lens_distance_mm", "NaN"]),
        (lambda: glare.image(125.0, 1000.0, 1.33, tolerance=2.0), ["tolerance", "(0, 1)"]),
    ],
)
def test_errors_name_field_value_and_allowed(call, words):
    with pytest.raises(ValueError) as info:
        call()
    assert isinstance(info.value, glare.GlareError)
    message = str(info.value)
    for word in words:
        assert word in message, (word, message)


@pytest.mark.parametrize(
    "call",
    [
        lambda: glare.mie("ten", 1.33, 90.0),
        lambda: glare.mie(10.0, "1.33", 90.0),
        lambda: glare.efficiencies(10.0, None),
        lambda: glare.orders("90", 632.0),
        lambda: glare.debye(10.0, 1.33, 90.0, 1.5),
    ],
)
def test_wrong_types_are_type_errors(call):
    with pytest.raises(TypeError):
        call()


def test_arrays_where_one_value_is_needed():
    with pytest.raises(ValueError, match="x"):
        glare.mie(np.array([1.0, 2.0]), 1.33, 90.0)
    with pytest.raises(ValueError, match="m"):
        glare.mie(1.0, np.array([1.33, 1.5]), 90.0)


def test_stiff_inputs_give_finite_numbers():
    # tiny and huge x, m → 1, large |m|, m < 1, the 0° and 180° ends
    for x, m in [(1e-8, 1.33), (1e5, 1.33 + 1e-9j), (100.0, 1.000001), (1000.0, 10 + 10j), (500.0, 0.75)]:
        r = glare.mie(x, m, [0.0, 90.0, 180.0])
        for v in (r.qext, r.qsca, r.qback, r.g):
            assert np.isfinite(v), (x, m)
        assert np.all(np.isfinite(r.s1)) and np.all(np.isfinite(r.s2))
    img = glare.image(179.0, 500.0, 1.33, 3.6)
    assert np.all(np.isfinite(img.intensity)) and img.window_deg[1] == 180.0
