"""glare.recommend (light placement on a sessile drop) and the ellipsoid forward/inverse, checked
against closed forms and the reflection law computed here, not against the library's own output."""
import math

import numpy as np
import pytest

import glare


def _free_sphere_scene():
    lines = [
        line
        for line in glare.default_scene().splitlines()
        if not line.strip().startswith(("contact_angle_deg", "receding_contact_angle_deg"))
    ]
    return "\n".join(lines) + "\n"


def test_recommend_the_paper_rig():
    rec = glare.recommend()
    gamma_r = rec["receding_contact_angle_deg"]
    assert rec["contact_angle_deg"] == 80.0 and gamma_r == 66.0
    assert {l["name"] for l in rec["lights"]} == {"red", "green"}
    for light in rec["lights"]:
        m = glare.index("water-iapws", light["peak_nm"]).m.real
        assert abs(light["m_relative"] - m) < 1e-12
        # orders 3k coalesce with p = 0 at Θ = 2 arccos(m/2) (paper section 4.1)
        big = math.degrees(2 * math.acos(m / 2))
        assert light["optimal"] and abs(light["scattering_angle_deg"] - big) < 1e-9
        # p = 0 on the drop down to γ_r: sin Φ_min = 2 sin(Θ/2) cos γ_r
        phi_min = math.degrees(math.asin(2 * math.sin(math.radians(big / 2)) * math.cos(math.radians(gamma_r))))
        assert abs(light["elevation_min_deg"] - phi_min) < 1e-9
        phi, theta = light["elevation_deg"], light["azimuth_deg"]
        assert phi >= phi_min - 1e-12
        # the azimuth keeps Θ: cos Θ = cos θ cos Φ
        cos_big = math.cos(math.radians(theta)) * math.cos(math.radians(phi))
        assert abs(math.degrees(math.acos(cos_big)) - big) < 1e-9
        # the recommended p = 0 point is on the cap (normal bisecting camera and light: n_z ≥ cos γ)
        pts = glare.orders(theta, light["peak_nm"], elevation_deg=phi, side=light["side"], contact_angle_deg=80.0)
        assert [p for p in pts if p.p == 0][0].status == "on_drop"
        assert light["tolerance"]["alignment_deg"] == 2.0
    assert rec["reasoning"] and "elapsed_s" in rec and rec["model"]


def test_recommend_a_free_sphere_is_horizontal():
    rec = glare.recommend(_free_sphere_scene(), alignment_tolerance_deg=1.0, box_points=5)
    assert rec["contact_angle_deg"] is None
    for light in rec["lights"]:
        assert light["elevation_min_deg"] is None and light["elevation_deg"] == 0.0
        assert abs(light["azimuth_deg"] - light["scattering_angle_deg"]) < 1e-9
        assert light["tolerance"]["alignment_deg"] == 1.0


def test_recommend_bad_input(tmp_path):
    with pytest.raises(glare.GlareError, match="alignment_tolerance_deg"):
        glare.recommend(alignment_tolerance_deg=-1.0)
    with pytest.raises(glare.GlareError, match="box_points"):
        glare.recommend(box_points=1)
    with pytest.raises(glare.GlareError, match="nowhere.toml"):
        glare.recommend(str(tmp_path / "nowhere.toml"))


def _reflects_into_pinhole(point, light, pinhole):
    d = np.array(light["direction"])  # propagation direction of the plane wave
    n = np.array(point["normal"])
    r = d - 2 * np.dot(d, n) * n
    to_pinhole = np.array(pinhole) - np.array(point["surface_point"])
    return np.linalg.norm(np.cross(r, to_pinhole / np.linalg.norm(to_pinhole)))


def test_ellipsoid_forward_obeys_the_reflection_law():
    for aspect, phi in ((1.0, 0.0), (1.3, 30.0), (1.05, 120.0), (1.8, 89.0)):
        f = glare.ellipsoid_forward(aspect, phi)
        assert abs(f["ellipsoid"]["aspect"] - aspect) < 1e-12 and f["contour_px"].shape == (360, 2)
        lights = {l["name"]: l for l in f["rig"]["lights"]}
        lateral = [g for g in f["glare_points"] if g["order"] == 0]
        assert {g["light"] for g in lateral} == {"red", "green"}
        for g in lateral:
            assert _reflects_into_pinhole(g, lights[g["light"]], f["rig"]["pinhole_mm"]) < 1e-9
            # on the ellipsoid: Σ ((x − f0)·f̂_i / |f_i|)² = 1 (paper Eq. 14)
            x = np.array(g["surface_point"]) - np.array(f["ellipsoid"]["center_mm"])
            axes = np.array(f["ellipsoid"]["axes_mm"])
            assert abs(sum((x @ a / (a @ a)) ** 2 for a in axes) - 1.0) < 1e-9
            assert abs(g["delta_px"] - (g["sensor_px"][0] - f["contour"]["axis_u_px"])) < 1e-9


def test_ellipsoid_delta_mirror_symmetry_and_grid():
    aspects = np.array([1.0, 1.2, 1.4])[:, None]
    phis = np.array([0.0, 30.0, 60.0, 90.0])[None, :]
    d = glare.ellipsoid_delta(aspects, phis)
    assert d["lights"][:2] == ["red", "green"] and d["order"][:2] == [0, 0]
    red, green = d["delta_px"]["red"], d["delta_px"]["green"]
    assert red.shape == (3, 4) and red.dtype == np.float64 and not np.isnan(red).any()
    # red right and green left are mirror images (y → −y): Δ_red(A, φ) = −Δ_green(A, −φ)
    mirrored = glare.ellipsoid_delta(aspects, -phis)["delta_px"]["green"]
    assert np.allclose(red, -mirrored, atol=1e-7)
    # a sphere: the same Δ at every φ
    assert np.ptp(red[0]) < 1e-7
    # the same numbers as the full forward model
    f = glare.ellipsoid_forward(1.2, 60.0)
    assert abs([g for g in f["glare_points"] if g["light"] == "red"][0]["delta_px"] - red[1, 2]) < 1e-9
    assert isinstance(glare.ellipsoid_delta(1.2, 60.0)["delta_px"]["red"], float)


def test_ellipsoid_inverse_round_trip():
    f = glare.ellipsoid_forward(1.25, 40.0)
    g = {p["light"]: p for p in f["glare_points"] if p["order"] == 0}
    delta = {n: g[n]["delta_px"] for n in ("red", "green")}
    height = {n: g[n]["height_px"] for n in ("red", "green")}
    r = glare.ellipsoid_inverse(delta, height, pixel_error_px=0.1)
    assert r["fits"] and r["residual_px"] < 1e-6
    best = min(r["solutions"], key=lambda s: abs(s["aspect"] - 1.25) + abs(s["rotation_deg"] - 40.0) / 100)
    assert abs(best["aspect"] - 1.25) < 1e-6 and abs(best["rotation_deg"] - 40.0) < 1e-4
    assert "statement" in r and r["model"]
    # many frames at once: one value per frame, one solver
    shapes = [(1.1, 20.0), (1.25, 40.0), (1.0, 0.0)]
    frames = [{p["light"]: p for p in glare.ellipsoid_forward(a, phi)["glare_points"]} for a, phi in shapes]
    many = glare.ellipsoid_inverse(
        {n: np.array([fr[n]["delta_px"] for fr in frames]) for n in ("red", "green")},
        {n: np.array([fr[n]["height_px"] for fr in frames]) for n in ("red", "green")},
        pixel_error_px=0.1,
    )
    assert many["aspect"].shape == (3,) and many["fits"].dtype == np.bool_ and many["fits"].all()
    assert np.allclose(many["aspect"], [a for a, _ in shapes], atol=1e-5)
    assert not many["rotation_defined"][2]  # a sphere has no φ


def test_ellipsoid_bad_input():
    with pytest.raises(glare.GlareError, match="aspect"):
        glare.ellipsoid_forward(0.0)
    with pytest.raises(glare.GlareError, match="contour_points"):
        glare.ellipsoid_forward(1.2, contour_points=2)
    with pytest.raises(glare.GlareError, match="light"):
        glare.ellipsoid_inverse({"purple": 1.0})
    with pytest.raises(glare.GlareError, match="pixel_error_px"):
        glare.ellipsoid_inverse({"red": 1.0}, pixel_error_px=0.0)
    with pytest.raises(glare.GlareError, match="height_px"):
        glare.ellipsoid_inverse({"red": 1.0}, {"green": 1.0})
    with pytest.raises(glare.GlareError, match="delta_px"):
        glare.ellipsoid_inverse({"red": float("nan")})
    with pytest.raises(glare.GlareError, match="measurements"):
        glare.ellipsoid_inverse({})
