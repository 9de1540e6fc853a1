#!/usr/bin/env python3
"""Writes a PARAMETRIC STAND-IN for an RGB camera and an objective lens (NOT measurements).

camera_rgb.csv: S_k(l) = QE(l) * CFA_k(l) * IRCUT(l) (paper Eq. 5: filter transmittance x sensor
responsivity), normalised so that the largest value over all channels is 1.
  QE(l)    = exp(-((l - 560)/230)^2)                   broad front-side silicon response
  CFA_B(l) = 0.03 + 0.97 exp(-(l - 460)^2 / (2 * 32^2))  blue dye
  CFA_G(l) = 0.03 + 0.97 exp(-(l - 535)^2 / (2 * 38^2))  green dye
  CFA_R(l) = 0.03 + 0.97 / (1 + exp(-(l - 588)/11))      red dye (long-pass)
  IRCUT(l) = 1 / (1 + exp((l - 660)/9))                   IR-cut filter
The shapes are typical of Bayer CMOS colour cameras (blue and green dyes overlapping around
490-520 nm, red long-pass from ~590 nm, an IR-cut near 660 nm); the numbers are chosen, not
fitted to any camera. 380-780 nm in 2 nm steps.

lens_apo.csv: T(l) = 0.92 / (1 + exp(-(l - 395)/8)) - 0.04 exp(-((l - 700)/60)^2), a coated
apochromatic objective: flat ~0.92 over the visible, falling off in the near UV.

Run: python3 make_camera_rgb.py  (writes the CSVs next to this script)
"""
import math
import os


def qe(l):
    return math.exp(-(((l - 560.0) / 230.0) ** 2))


def gauss(l, c, s):
    return math.exp(-((l - c) ** 2) / (2.0 * s * s))


def cfa(ch, l):
    if ch == "B":
        return 0.03 + 0.97 * gauss(l, 460.0, 32.0)
    if ch == "G":
        return 0.03 + 0.97 * gauss(l, 535.0, 38.0)
    return 0.03 + 0.97 / (1.0 + math.exp(-(l - 588.0) / 11.0))


def ircut(l):
    return 1.0 / (1.0 + math.exp((l - 660.0) / 9.0))


def lens(l):
    return 0.92 / (1.0 + math.exp(-(l - 395.0) / 8.0)) - 0.04 * math.exp(-(((l - 700.0) / 60.0) ** 2))


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    grid = list(range(380, 781, 2))
    raw = {ch: [qe(l) * cfa(ch, l) * ircut(l) for l in grid] for ch in "RGB"}
    peak = max(max(v) for v in raw.values())
    lines = [
        "# PARAMETRIC STAND-IN for an RGB camera, not a measured camera: written by make_camera_rgb.py",
        "# S_k = QE x colour-filter dye x IR-cut (formulas in the script), scaled to a largest value of 1.",
        "# Replace it with your camera's curves (manufacturer data sheet) for real measurements.",
        "wavelength_nm,R,G,B",
    ]
    for i, l in enumerate(grid):
        lines.append(f"{l},{raw['R'][i] / peak:.6e},{raw['G'][i] / peak:.6e},{raw['B'][i] / peak:.6e}")
    with open(os.path.join(here, "camera_rgb.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")
    lines = [
        "# PARAMETRIC STAND-IN for an apochromatic objective lens, not a measurement: written by make_camera_rgb.py",
        "wavelength_nm,transmittance",
    ]
    for l in grid:
        lines.append(f"{l},{lens(l):.6f}")
    with open(os.path.join(here, "lens_apo.csv"), "w") as f:
        f.write("\n".join(lines) + "\n")


if __name__ == "__main__":
    main()
