"""glare.transfer_matrix and glare.correct_frame (paper Eq. 13): a frame mixed here with numpy
from known single-light images comes back apart."""
import numpy as np
import pytest

import glare

# a raw T (channels R, G, B × lights red, green, blue) with crosstalk, as ASC gives
RAW = [[0.90, 0.20, 0.02], [0.10, 0.80, 0.25], [0.01, 0.15, 0.70]]
LIGHTS = ["red", "green", "blue"]


def test_transfer_matrix_inverts_the_normalised_t():
    m = glare.transfer_matrix(RAW, lights=LIGHTS)
    assert m["lights"] == LIGHTS and m["channels"] == ["R", "G", "B"]
    tn, c = np.array(m["transfer_normalized"]), np.array(m["correction"])
    # normalised T: each column over its largest entry
    assert np.allclose(tn, np.array(RAW) / np.array(RAW).max(axis=0), atol=1e-15)
    assert np.allclose(c @ tn, np.eye(3), atol=1e-12)
    assert abs(m["condition_number"] - np.linalg.cond(tn)) < 1e-9 * m["condition_number"]
    # the dict round-trips, as the matrix file does
    again = glare.transfer_matrix(m)
    assert again["correction"] == m["correction"]


def test_correct_frame_separates_a_mixed_frame():
    rng = np.random.default_rng(7)
    h, w = 40, 56
    lights = rng.uniform(0, 20000, size=(3, h, w))
    m = glare.transfer_matrix(RAW, lights=LIGHTS)
    tn = np.array(m["transfer_normalized"])
    dark = np.array([100.0, 120.0, 90.0])
    frame = np.einsum("ki,ihw->hwk", tn, lights) + dark
    frame[3, 5, 1] = 65535.0  # one clipped pixel
    frame = np.clip(np.rint(frame), 0, 65535).astype(np.uint16)
    r = glare.correct_frame(frame, RAW, lights=LIGHTS, dark=dark, float=True)
    assert r["lights"] == LIGHTS and r["images"].shape == (3, h, w) and r["images"].dtype == np.float32
    assert r["mask"].shape == (h, w) and r["mask"].dtype == np.uint8
    assert r["mask"][3, 5] == 255 and r["mask"].sum() == 255 and r["stats"]["saturated_pixels"] == 1
    ok = r["mask"] == 0
    # rounding to counts (±0.5 per channel) through C, plus f32 arithmetic
    bound = 0.5 * np.abs(np.array(m["correction"])).sum(axis=1).max() + 0.01
    assert np.abs(r["images"] - lights)[:, ok].max() < bound
    # 16-bit output: rounded and clamped, the same numbers otherwise
    r16 = glare.correct_frame(frame, m, dark=dark)
    assert r16["images"].dtype == np.uint16
    expect = np.clip(np.rint(r["images"]), 0, 65535)
    assert np.abs(r16["images"].astype(float) - expect)[:, ok].max() <= 1.0
    # an 8-bit frame saturates at 255
    r8 = glare.correct_frame(np.full((2, 3, 3), 255, np.uint8), RAW)
    assert r8["mask"].all() and r8["stats"]["saturation"] == 255
    assert "Eq. 13" in r["model"]


def test_correct_frame_bad_input(tmp_path):
    good = np.zeros((4, 4, 3), np.uint16)
    with pytest.raises(glare.GlareError, match="frame"):
        glare.correct_frame(np.zeros((4, 4, 3)), RAW)  # float64 counts
    with pytest.raises(glare.GlareError, match="frame"):
        glare.correct_frame(np.zeros((4, 4), np.uint16), RAW)
    with pytest.raises(glare.GlareError, match="frame channels"):
        glare.correct_frame(np.zeros((4, 4, 4), np.uint16), RAW)
    with pytest.raises(glare.GlareError, match="saturation"):
        glare.correct_frame(good, RAW, saturation=0)
    with pytest.raises(glare.GlareError, match="dark"):
        glare.correct_frame(good, RAW, dark=[1.0, 2.0])
    with pytest.raises(glare.GlareError):
        glare.transfer_matrix([[1.0, 1.0], [1.0, 1.0], [1.0, 1.0]])  # singular T
    with pytest.raises(glare.GlareError, match="nowhere.json"):
        glare.correct_frame(good, str(tmp_path / "nowhere.json"))
    with pytest.raises(TypeError):
        glare.correct_frame(good, 3.0)
