"""glare.run_scene returns what `glare run` writes to report.json; glare.study runs a figure study."""
import json
import pathlib

import pytest

import glare

ROOT = pathlib.Path(__file__).resolve().parents[2]

# a GO-only variant of the paper rig (no wave-optics images), fast enough for every test run
def _go_only():
    text = glare.default_scene()
    assert "[outputs]" in text and "images = true" in text
    return text.replace("images = true", "images = false")


def test_default_scene_round_trips():
    text = glare.default_scene()
    assert "diameter_mm = 2.0" in text and "peak_nm = 632.0" in text


def test_run_scene_from_toml_text_matches_the_library_numbers():
    r = glare.run_scene(_go_only())
    assert set(r) >= {"scene", "lights", "model", "elapsed_s", "plots", "alignment_tolerance_deg"}
    assert r["plots"] == [] and r["scene"]["droplet"]["diameter_mm"] == 2.0
    red = next(l for l in r["lights"] if l["name"] == "red")
    # the same numbers as the scalar functions
    assert red["m_relative"] == glare.index("water-iapws", 632.0).m.real
    assert abs(red["x"] - glare.sphere(2.0, 632.0).x) < 1e-9
    assert abs(red["optimal_azimuth_deg"] - glare.rainbows(632.0).optimal_azimuth_deg) < 1e-12
    bows = {b["p"]: b["theta_deg"] for b in red["rainbows"]}
    assert bows[2] == glare.rainbow(2, 632.0).theta_deg
    at = red["glare_points_at_azimuth"]
    # the default rig's lights stand at Φ = 45°: GO at the scattering angle cos Θ = cos θ cos Φ
    assert red["elevation_deg"] == 45.0
    ours = glare.orders(
        red["azimuth_deg"],
        632.0,
        elevation_deg=red["elevation_deg"],
        side=red["side"],
        pmax=r["scene"]["study"]["pmax"],
    )
    assert abs(ours[0].scattering_angle_deg - red["scattering_angle_deg"]) < 1e-12
    assert [(g["p"], g["w"]) for g in at] == [(g.p, g.w) for g in ours]
    assert red["wave"] is None  # images = false: no wave optics computed
    json.dumps(r)  # plain Python objects


def test_run_scene_from_a_file_writes_the_report(tmp_path):
    path = tmp_path / "scene.toml"
    path.write_text(_go_only().replace("plots = true", "plots = false"))
    out = tmp_path / "report"
    r = glare.run_scene(path, out=out)
    assert (out / "report.json").exists() and (out / "report.md").exists()
    on_disk = json.loads((out / "report.json").read_text())
    assert on_disk["lights"][0]["x"] == r["lights"][0]["x"]
    r2 = glare.run_scene(str(path))
    assert r2["lights"][0]["glare_points_at_azimuth"] == r["lights"][0]["glare_points_at_azimuth"]


def test_run_scene_errors_name_the_field(tmp_path):
    with pytest.raises(ValueError, match="droplet.diameter_mm"):
        glare.run_scene(_go_only().replace("diameter_mm = 2.0", "diameter_mm = -2.0"))
    with pytest.raises(ValueError, match="line"):
        glare.run_scene(_go_only().replace("diameter_mm = 2.0", 'diameter_mm = "big"'))
    with pytest.raises(glare.GlareError, match="no-such-scene.toml"):
        glare.run_scene(tmp_path / "no-such-scene.toml")
    with pytest.raises(TypeError):
        glare.run_scene(3.0)


def test_study_fig18_panels():
    r = glare.study(ROOT / "studies" / "fig18.toml")
    assert len(r["panels"]) >= 2
    assert all("peaks" in p for p in r["panels"])


def test_run_scene_default_rig_with_images():
    r = glare.run_scene()  # the paper rig, wave optics included (a few seconds)
    red = next(l for l in r["lights"] if l["name"] == "red")
    wave = red["wave"]
    assert wave["mie_terms"] > 10_000 and len(wave["panels"]) == 2  # light azimuth + optimal
    panel = wave["panels"][0]
    assert panel["theta0_deg"] == red["scattering_angle_deg"]  # Θ of the light at θ = 95°, Φ = 45°
    assert panel["relative_error_estimate"] < 1e-5 and panel["peaks"]
    # the panel's image peaks are the ones glare.image finds at the same settings
    img = glare.image(red["scattering_angle_deg"], wave["x"], glare.sphere(2.0, 632.0).m, 3.6)
    brightest = max(panel["peaks"], key=lambda p: p["relative"])
    assert abs(brightest["w"] - max(img.peaks, key=lambda p: p.intensity).w) < 0.01
