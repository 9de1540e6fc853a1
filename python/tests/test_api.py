"""Shapes, dtypes, scalar and array arguments, and the numbers the README and the paper give."""
import math

import numpy as np
import pytest

import glare

WATER_632 = 1.331765821509403  # IAPWS R9-97 water in Ciddor air, 632 nm, 20 °C (README)


def test_index_scalar_and_arrays():
    r = glare.index("water", 632.0)
    assert isinstance(r.m, complex) and isinstance(r.wavelength_nm, float)
    assert abs(r.m.real - WATER_632) < 1e-12 and r.m.imag == 0.0
    assert "water-iapws" in r.model and "air-ciddor" in r.model
    wl = np.array([[455.0, 521.0, 632.0]])
    t = np.array([[10.0], [20.0]])
    r = glare.index("water-iapws", wl, temperature_c=t)
    assert r.m.shape == (2, 3) and r.m.dtype == np.complex128
    assert r.n_particle.shape == (2, 3) and r.temperature_c.shape == (2, 3)
    assert abs(r.m[1, 2] - WATER_632) < 1e-12
    # dispersion: shorter wavelength, higher index; colder water, higher index
    assert np.all(np.diff(r.m.real, axis=1) < 0) and np.all(r.m.real[0] > r.m.real[1])
    # a list works like an array, a bubble is m < 1
    bubble = glare.index("air", [632.0], surrounding="water")
    assert bubble.m.shape == (1,) and 0.74 < bubble.m[0].real < 0.76


def test_sphere_and_size_parameter():
    s = glare.sphere(2.0, 632.0)
    assert abs(s.x - 9944.45119318198) < 1e-6 and abs(s.m - WATER_632) < 1e-12
    x = glare.size_parameter(2.0, 632.0, s.n_surrounding)
    assert x == s.x
    xs = glare.size_parameter(np.array([1.0, 2.0]), 632.0)
    assert xs.shape == (2,) and abs(xs[1] - 2 * xs[0]) < 1e-9
    s = glare.sphere([1.0, 2.0], [[521.0], [632.0]])
    assert s.x.shape == (2, 2) and s.m.shape == (2, 2)
    names = [n for n, _ in glare.media()]
    assert "water-iapws" in names and "air" in names


def test_orders_records_and_arrays():
    # paper Fig. 9b / README: red light at 105°: p = 0 at w ≈ 0.60876, p = 3 at w ≈ 0.72528
    pts = glare.orders(105.0, 632.0)
    assert all(isinstance(p, glare.GlarePoint) for p in pts)
    p0 = [p for p in pts if p.p == 0][0]
    p3 = [p for p in pts if p.p == 3 and p.visible][0]
    assert abs(p0.w - math.cos(math.radians(52.5))) < 1e-12
    assert p0.relative_intensity == 1.0 and p0.intensity_par is not None
    assert abs(p3.w - 0.72528) < 1e-5 and abs(p3.relative_intensity - 7.4114e-2) < 1e-5
    same = glare.orders(105.0, index=WATER_632)
    assert [(p.p, p.q, p.w) for p in same] == [(p.p, p.q, p.w) for p in pts]
    table = glare.orders(np.array([95.0, 105.0, 125.0]), 632.0, as_arrays=True)
    n = len(table["w"])
    for key in ("theta_deg", "m", "p", "q", "k", "w", "tau_deg", "relative_intensity", "visible"):
        assert table[key].shape == (n,), key
    assert table["p"].dtype == np.int64 and table["visible"].dtype == np.bool_
    assert set(table["theta_deg"]) == {95.0, 105.0, 125.0}
    assert n == sum(len(glare.orders(t, 632.0)) for t in (95.0, 105.0, 125.0))
    # undefined entries are NaN exactly where the records say None (a bubble: no refraction in
    # for cos τ > m; divergent points at 0°/180° have no intensity)
    thetas = np.array([0.0, 60.0, 150.0])
    records = glare.orders(thetas, index=0.75)
    table = glare.orders(thetas, index=0.75, as_arrays=True)
    for key in ("tau_prime_deg", "relative_intensity", "intensity_par"):
        none = np.array([getattr(r, key) is None for r in records])
        assert none.any() and np.array_equal(np.isnan(table[key]), none), key


def test_orders_of_an_elevated_light_in_the_image_plane():
    # a light at azimuth θ, elevation Φ scatters at cos Θ = cos θ cos Φ; its p = 0 glare point sits
    # where the normal bisecting camera (x̂) and light s = (−cos θ cos Φ, σ sin θ cos Φ, sin Φ)
    # meets the sphere: (u, v) = (n_y, n_z) (the rig frame)
    theta, phi = 110.0, 30.0
    for side, sigma in (("right", 1.0), ("left", -1.0)):
        pts = glare.orders(theta, 632.0, elevation_deg=phi, side=side)
        big_theta = math.degrees(math.acos(math.cos(math.radians(theta)) * math.cos(math.radians(phi))))
        assert all(abs(p.scattering_angle_deg - big_theta) < 1e-9 for p in pts)
        t, f = math.radians(theta), math.radians(phi)
        s = np.array([-math.cos(t) * math.cos(f), sigma * math.sin(t) * math.cos(f), math.sin(f)])
        n = (np.array([1.0, 0.0, 0.0]) + s) / np.linalg.norm(np.array([1.0, 0.0, 0.0]) + s)
        p0 = [p for p in pts if p.p == 0][0]
        assert abs(p0.u - n[1]) < 1e-12 and abs(p0.v - n[2]) < 1e-12
        for p in pts:
            assert abs(math.hypot(p.u, p.v) - abs(p.w)) < 1e-12
        # the same glare points as a light in the horizontal plane at Θ
        flat = glare.orders(big_theta, 632.0)
        assert [(p.p, round(p.w, 12)) for p in pts] == [(p.p, round(p.w, 12)) for p in flat]
    assert all(p.v == 0.0 for p in glare.orders(theta, 632.0))
    grid = glare.orders(120.0, 632.0, elevation_deg=np.array([0.0, 15.0, 30.0]), as_arrays=True)
    assert set(grid["elevation_deg"]) == {0.0, 15.0, 30.0} and not np.any(np.isnan(grid["u"]))
    # on the camera axis the glare points are rings: (u, v) is the ring's point on the light's
    # side of the horizontal plane
    for side, sign in (("right", 1.0), ("left", -1.0)):
        axis = glare.orders(180.0, 632.0, side=side, as_arrays=True)
        assert np.all(np.abs(axis["v"]) < 1e-12)
        assert np.allclose(axis["u"], sign * axis["w"], rtol=0, atol=1e-12)
    assert set(axis["status"]) == {"on_drop"} and axis["go_visible"].dtype == np.bool_


def _normal(theta, phi, sigma=1.0):
    t, f = math.radians(theta), math.radians(phi)
    s = np.array([-math.cos(t) * math.cos(f), sigma * math.sin(t) * math.cos(f), math.sin(f)])
    return (np.array([1.0, 0.0, 0.0]) + s) / np.linalg.norm(np.array([1.0, 0.0, 0.0]) + s)


def test_orders_on_a_sessile_drop():
    # a cap of contact angle γ on a horizontal substrate at z = cos γ (drop radii): the p = 0
    # point (at the bisecting normal n) is on the drop iff n_z ≥ cos γ (paper section 4.1)
    gamma = 80.0
    flat = glare.orders(95.0, 632.0, contact_angle_deg=gamma)
    p0 = [p for p in flat if p.p == 0][0]
    assert p0.status == "off_cap" and p0.go_visible and not p0.visible
    assert abs(p0.path[0][2] - _normal(95.0, 0.0)[2]) < 1e-12
    for phi in (30.0, 45.0, 60.0):
        p0 = [p for p in glare.orders(95.0, 632.0, elevation_deg=phi, contact_angle_deg=gamma) if p.p == 0][0]
        on = _normal(95.0, phi)[2] >= math.cos(math.radians(gamma))
        assert (p0.status == "on_drop") == on, phi
        assert p0.visible == on and p0.uv == (p0.u, p0.v)
        assert np.allclose(p0.path[0], _normal(95.0, phi), atol=1e-12)
    # the paper's rig (θ = 95°, Φ = 45°, γ = 80°) shows its p = 0 points; a free sphere shows all
    free = glare.orders(95.0, 632.0, elevation_deg=45.0)
    assert all(p.status == "on_drop" and p.visible == p.go_visible for p in free)
    # a light below the substrate (Φ < 0) loses everything to it
    low = glare.orders(95.0, 632.0, elevation_deg=-10.0, contact_angle_deg=gamma, as_arrays=True)
    assert set(low["status"]) == {"substrate"} and not low["visible"].any()
    # arrays carry the status per point and agree with the records
    table = glare.orders(95.0, 632.0, elevation_deg=np.array([0.0, 45.0]), contact_angle_deg=gamma, as_arrays=True)
    recs = glare.orders(95.0, 632.0, elevation_deg=np.array([0.0, 45.0]), contact_angle_deg=gamma)
    assert list(table["status"]) == [r.status for r in recs]
    assert np.array_equal(table["visible"], [r.visible for r in recs])
    for bad in (0.0, 180.0, float("nan")):
        with pytest.raises(glare.GlareError, match="contact_angle_deg"):
            glare.orders(95.0, 632.0, contact_angle_deg=bad)


def test_orders_divergent_at_the_rainbow():
    rb = glare.rainbow(2, 632.0)
    pts = glare.orders(rb.theta_deg, 632.0)
    p2 = [p for p in pts if p.p == 2]
    assert p2 and all(p.divergent and p.relative_intensity is None for p in p2)


def test_rainbow_scalar_arrays_and_table():
    rb = glare.rainbow(2, 632.0)
    assert abs(rb.theta_deg - 137.7421) < 1e-4 and abs(rb.w + 0.86147) < 1e-5
    assert isinstance(rb.p, int) and isinstance(rb.theta_deg, float)
    # cos²τ = (p² − m²)/(p² − 1)
    m = rb.m
    assert abs(math.cos(math.radians(rb.tau_deg)) ** 2 - (4 - m * m) / 3) < 1e-12
    both = glare.rainbow([2, 3], 632.0)
    assert both.theta_deg.shape == (2,) and abs(both.theta_deg[1] - 129.4333) < 1e-4
    grid = glare.rainbow(np.array([[2], [3]]), np.linspace(450.0, 650.0, 5))
    assert grid.theta_deg.shape == (2, 5) and grid.p.shape == (2, 5)
    # the primary bow lies at larger scattering angles in the blue (m grows): red outside
    assert np.all(np.diff(grid.theta_deg[0]) < 0)
    t = glare.rainbows(632.0)
    assert abs(t.edge_ray_p1_deg - 82.6662) < 1e-4 and abs(t.optimal_azimuth_deg - 96.4998) < 1e-4
    assert [r.p for r in t.rainbows] == list(range(2, 11)) and t.critical_angle_deg is None
    bubble = glare.rainbows(index=0.75)
    assert bubble.rainbows == [] and abs(bubble.critical_angle_deg - math.degrees(math.asin(0.75))) < 1e-12


def test_mie_shapes_and_dtypes():
    r = glare.mie(50.0, 1.5 + 0.01j, 90.0)
    assert isinstance(r.s1, complex) and isinstance(r.angles_deg, float)
    angles = np.linspace(0.0, 180.0, 12).reshape(3, 4)
    r = glare.mie(50.0, 1.5 + 0.01j, angles)
    assert r.s1.shape == (3, 4) and r.s1.dtype == np.complex128 and r.s2.shape == (3, 4)
    assert r.a.shape == (r.terms,) and r.a.dtype == np.complex128
    assert r.qabs > 0 and abs(r.qext - r.qsca - r.qabs) < 1e-13 * r.qext
    # optical theorem: Q_ext = 4/x² Re S(0), and S1 = S2 at 0°, S1 = −S2 at 180°
    r = glare.mie(50.0, 1.5 + 0.01j, [0.0, 180.0])
    assert abs(r.qext - 4 / 50.0**2 * r.s1[0].real) < 1e-13 * r.qext
    assert r.s1[0] == r.s2[0] and r.s1[1] == -r.s2[1]
    mu = r.mueller()
    assert mu["s11"].shape == (2,) and np.all(mu["s11"] > 0)
    angles = np.linspace(0.0, 180.0, 20001)
    p = glare.mie(5.0, 1.33, angles).phase_function()
    integral = np.trapezoid(p * np.sin(np.radians(angles)), np.radians(angles)) * 2 * np.pi
    assert abs(integral - 1.0) < 1e-6
    # integers and numpy scalars are accepted where floats are
    assert glare.mie(np.float64(50.0), 1.5, np.int64(90)).s1 == glare.mie(50, 1.5, 90).s1


def test_mie_term_rules():
    default = glare.mie(100.0, 1.33, 90.0)
    w = glare.mie(100.0, 1.33, 90.0, wiscombe=True)
    fixed = glare.mie(100.0, 1.33, 90.0, terms=150)
    assert w.terms == default.wiscombe_terms and fixed.terms == 150
    assert abs(w.s1 - default.s1) < 1e-6 * abs(default.s1)
    assert "Wiscombe" in w.model and "fixed 150" in fixed.model


def test_efficiencies_scalar_array_broadcast():
    q = glare.efficiencies(10.0, 1.33)
    assert isinstance(q.qext, float) and isinstance(q.g, float)
    x = np.linspace(0.01, 100.0, 1000)
    q = glare.efficiencies(x, 1.33 + 1e-3j)
    assert q.qext.shape == (1000,) and q.qext.dtype == np.float64
    assert np.all(q.qabs > 0) and np.all(np.isfinite(q.qback))
    ms = np.array([[1.33], [1.5 + 0.1j]])
    q = glare.efficiencies(np.array([1.0, 10.0, 100.0]), ms)
    assert q.qext.shape == (2, 3) and q.m.shape == (2, 3)
    assert q.qext[1, 2] == glare.efficiencies(100.0, 1.5 + 0.1j).qext
    # large spheres: extinction paradox, Q_ext → 2
    assert abs(glare.efficiencies(1e5, 1.33).qext - 2.0) < 0.01


def test_debye_orders_sum_to_mie():
    x, m = 1000.0, 1.3317 + 1e-8j
    angles = np.array([30.0, 96.5, 137.7, 180.0])
    d = glare.debye(x, m, angles, [0, 1, 2, 3], split_p0=True)
    assert d.s1.shape == (4, 4) and d.s1.dtype == np.complex128 and d.orders == [0, 1, 2, 3]
    mie = glare.mie(x, m, angles)
    total1 = d.s1.sum(axis=0) + d.remainder_s1
    total2 = d.s2.sum(axis=0) + d.remainder_s2
    scale = np.abs(mie.s1).max()
    assert np.abs(total1 - mie.s1).max() < 1e-11 * scale
    assert np.abs(total2 - mie.s2).max() < 1e-11 * scale
    assert np.abs(d.diffraction_s1 + d.reflection_s1 - d.s1[0]).max() < 1e-11 * scale
    one = glare.debye(x, m, 137.7, 2)
    assert isinstance(one.s1, complex) and one.s1 == d.s1[2, 2]
    # the primary rainbow is p = 2: at 137.7° it outshines p = 3
    assert abs(d.s1[2, 2]) > abs(d.s1[3, 2])
    assert glare.debye(x, m, angles).orders == [0, 1, 2, 3]


def test_image_readme_peaks():
    # README / paper Figs. 9d/10d: red light at θ0 = 125°, 3.6° lens, p = 0 at w ≈ 0.45 and
    # two p = 3 points near 0.9 and at the edge
    s = glare.sphere(2.0, 632.0)
    img = glare.image(125.0, s.x, s.m, half_aperture_deg=3.6, orders=[0, 2, 3])
    assert img.w.shape == (1001,) and img.intensity.shape == (1001,)
    assert img.amplitude_par.dtype == np.complex128
    assert np.allclose(img.intensity, 0.5 * (img.intensity_par + img.intensity_perp))
    assert sorted(img.orders) == [0, 2, 3] and img.orders[3].shape == (1001,)
    strong = [(round(p.w, 5), p.p) for p in img.peaks if p.relative > 0.1]
    assert strong == [(0.44675, 0), (0.90643, 3), (0.98728, 3)], strong
    assert img.relative_error_estimate < 1e-6 and img.converged
    assert abs(img.peaks[2].w - math.cos(math.radians(62.5))) < 0.02  # p = 0 near cos(θ0/2)
    assert img.window_deg == pytest.approx((121.4, 128.6))


def test_image_arrays_of_angles_and_lens_forms():
    x, m = 2000.0, 1.3317
    w = np.linspace(-1.1, 1.1, 221)
    imgs = glare.image(np.array([100.0, 130.0]), x, m, 5.0, w)
    assert isinstance(imgs, list) and len(imgs) == 2
    single = glare.image(130.0, x, m, 5.0, w)
    assert np.array_equal(imgs[1].intensity, single.intensity)
    # an aperture of 2b at distance l is a half-angle atan(b/l)
    a = glare.image(130.0, x, m, w=w, aperture_mm=20.0, distance_mm=200.0)
    assert a.half_aperture_deg == pytest.approx(math.degrees(math.atan(0.05)))
    every = glare.image(130.0, x, m, 5.0, w, orders="all")
    assert sorted(every.orders) == list(range(8))


def test_orders_wave_ranks_the_images_of_the_orders():
    # paper Fig. 9b: at θ = 105° (red, 2 mm) the image shows p = 0 and p = 3, as GO says
    r = glare.orders_wave(105.0, 632.0, pmax=5)
    assert r["visible_orders"] == [0, 3]
    ranked = [o["p"] for o in r["orders"]]
    assert ranked[:2] == [0, 3] and sorted(ranked) == list(range(6))
    p0 = r["orders"][0]
    assert p0["rank"] == 1 and abs(p0["go_w"][0] - math.cos(math.radians(52.5))) < 1e-12
    # the image peak sits within the lens-window sweep of the GO point
    lo, hi = p0["go_sweep_ranges"][0]
    assert min(lo, hi) - 0.02 <= p0["peak_w"] <= max(lo, hi) + 0.02
    assert abs(r["x"] - glare.sphere(2.0, 632.0).x) < 1e-9
    with pytest.raises(ValueError, match="pmax"):
        glare.orders_wave(105.0, 632.0, pmax=500)
