"""glare: where the glare points of a droplet or bubble appear, in which colour, from which
scattering order, and where the lights must stand.

Lorenz–Mie theory, the Debye series, geometrical optics with rainbows and the van de Hulst–Wang
glare-point image, computed by the Rust library `glare` (the same code as the `glare` command
line). Every function takes numbers or numpy arrays where that makes sense and returns numpy
arrays of the inputs' shape; the GIL is released while it computes, so threads run in
parallel; bad input raises `glare.GlareError` (a `ValueError`) naming the field, the value and
what is allowed.

    >>> import glare
    >>> s = glare.sphere(diameter_mm=2.0, wavelength_nm=632.0)      # water drop in air, 20 °C
    >>> img = glare.image(125.0, s.x, s.m, half_aperture_deg=3.6, orders=[0, 2, 3])
    >>> [(round(p.w, 2), p.p) for p in img.peaks if p.relative > 0.1]
    [(0.45, 0), (0.91, 3), (0.99, 3)]

Conventions (as in the library): angles in degrees, vacuum wavelengths in nm, m = n + ik with
k ≥ 0 absorbing, time dependence exp(-iωt), S1/S2 as in Bohren & Huffman (1983), image
coordinate w with the p = 0 glare point of a light at θ at w = +cos(θ/2).
"""

from ._glare import (  # noqa: F401
    AiryResult,
    DebyeResult,
    Efficiencies,
    GlareError,
    GlarePoint,
    Image,
    ImagePeak,
    MieResult,
    Rainbow,
    RainbowTable,
    RelativeIndex,
    Sphere,
    __version__,
    airy,
    airy_ai,
    correct_frame,
    debye,
    default_scene,
    efficiencies,
    ellipsoid_delta,
    ellipsoid_forward,
    ellipsoid_inverse,
    image,
    index,
    media,
    mie,
    orders,
    orders_wave,
    rainbow,
    rainbows,
    recommend,
    run_scene,
    size_parameter,
    sphere,
    study,
    transfer_matrix,
)

__all__ = [
    "AiryResult",
    "DebyeResult",
    "Efficiencies",
    "GlareError",
    "GlarePoint",
    "Image",
    "ImagePeak",
    "MieResult",
    "Rainbow",
    "RainbowTable",
    "RelativeIndex",
    "Sphere",
    "__version__",
    "airy",
    "airy_ai",
    "correct_frame",
    "debye",
    "default_scene",
    "efficiencies",
    "ellipsoid_delta",
    "ellipsoid_forward",
    "ellipsoid_inverse",
    "image",
    "index",
    "media",
    "mie",
    "orders",
    "orders_wave",
    "rainbow",
    "rainbows",
    "recommend",
    "run_scene",
    "size_parameter",
    "sphere",
    "study",
    "transfer_matrix",
]
