#!/usr/bin/env python3
"""The glare-point image of a 2 mm water drop lit by a red LED (632 nm) at θ0 = 125°, seen
through a lens of 3.6° half-aperture (the paper's Fig. 10d): the total Lorenz–Mie image and the
images of the Debye orders p = 0, 2, 3, with every peak attributed to its order.

    python python/examples/glare_image.py                 # shows the figure
    python python/examples/glare_image.py --out fig.png   # writes it
    python python/examples/glare_image.py --no-plot       # prints the peaks only (no matplotlib)
"""
import argparse

import numpy as np

import glare


def compute(theta_deg=125.0, diameter_mm=2.0, wavelength_nm=632.0, half_aperture_deg=3.6):
    drop = glare.sphere(diameter_mm, wavelength_nm)  # water (IAPWS) in air at 20 °C
    img = glare.image(theta_deg, drop.x, drop.m, half_aperture_deg, orders=[0, 2, 3])
    return drop, img


def plot(img, out=None):
    import matplotlib

    if out:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    floor = img.intensity.max() * 1e-7  # the log axis spans seven decades below the peak
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for p, image in sorted(img.orders.items()):
        ax.semilogy(img.w, np.maximum(image, floor), lw=0.8, label=f"p = {p}")
    ax.semilogy(img.w, np.maximum(img.intensity, floor), "k", lw=1.0, label="Mie (all orders)")
    for peak in img.peaks:
        if peak.relative > 0.01:
            ax.annotate(f"p={peak.p}" if peak.p is not None else "other", (peak.w, peak.intensity), textcoords="offset points",
                        xytext=(0, 6), ha="center", fontsize=8)
    ax.axvline(np.cos(np.radians(img.theta_deg / 2)), color="0.5", ls="--", lw=0.8,
               label="p = 0 (geometrical optics)")
    ax.set_xlabel("w")
    ax.set_ylabel("intensity |A|²")
    ax.set_ylim(floor, img.intensity.max() * 3)
    ax.set_title(f"glare-point image, θ0 = {img.theta_deg}°, x = {img.x:.0f}, "
                 f"b/l = {img.half_aperture_deg:.2f}°")
    ax.legend(fontsize=8)
    fig.tight_layout()
    if out:
        fig.savefig(out, dpi=120)
    else:
        plt.show()


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--theta", type=float, default=125.0, help="scattering angle θ0 of the light, °")
    ap.add_argument("--out", help="write the figure to this file instead of showing it")
    ap.add_argument("--no-plot", action="store_true", help="print the peaks only")
    args = ap.parse_args(argv)
    drop, img = compute(args.theta)
    print(f"x = {drop.x:.3f}, m = {drop.m.real:.8f}; {img.quadrature_points} quadrature points, "
          f"error estimate {img.relative_error_estimate:.1e} of the peak")
    print(f"{'w':>9} {'relative':>10}  order")
    for peak in img.peaks:
        if peak.relative > 0.01:
            order = f"p = {peak.p}" if peak.p is not None else "other orders"
            print(f"{peak.w:9.5f} {peak.relative:10.4f}  {order}")
    if not args.no_plot:
        plot(img, args.out)
    return img


if __name__ == "__main__":
    main()
