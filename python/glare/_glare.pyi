"""Type stubs of the native module glare._glare (re-exported by the glare package).

Every numeric argument typed `Real`/`Complex` accepts a Python number or an array-like; outputs
typed `FloatOut`/`ComplexOut` are Python floats/complex numbers for scalar inputs and numpy arrays
of the broadcast input shape otherwise.
"""

import os
from typing import Any, Dict, List, Literal, Optional, Sequence, Tuple, Union, overload

import numpy as np
import numpy.typing as npt

Real = Union[float, int, npt.ArrayLike]
Complex = Union[complex, float, int, npt.ArrayLike]
Orders = Union[int, Sequence[int], npt.NDArray[np.integer]]
FloatOut = Union[float, npt.NDArray[np.float64]]
ComplexOut = Union[complex, npt.NDArray[np.complex128]]
IntOut = Union[int, npt.NDArray[np.int64]]

__version__: str

class GlareError(ValueError):
    """Bad input or a computation that could not reach its tolerance; the message names the
    field, the value and what is allowed."""

class RelativeIndex:
    wavelength_nm: FloatOut
    temperature_c: FloatOut
    n_particle: ComplexOut
    n_surrounding: ComplexOut
    m: ComplexOut
    model: str

class Sphere:
    x: FloatOut
    m: ComplexOut
    diameter_mm: FloatOut
    wavelength_nm: FloatOut
    n_surrounding: FloatOut
    model: str

class GlarePoint:
    theta_deg: float
    elevation_deg: float
    scattering_angle_deg: float
    u: float
    v: float
    uv: Tuple[float, float]
    status: Literal["on_drop", "off_cap", "substrate"]
    go_visible: bool
    path: List[List[float]]
    m: float
    p: int
    q: int
    k: int
    w: float
    tau_deg: float
    tau_prime_deg: Optional[float]
    deviation_deg: float
    intensity_par: Optional[float]
    intensity_perp: Optional[float]
    relative_intensity: Optional[float]
    visible: bool
    divergent: bool

class Rainbow:
    p: IntOut
    m: FloatOut
    theta_deg: FloatOut
    w: FloatOut
    tau_deg: FloatOut
    q: IntOut
    k: IntOut
    deviation_deg: FloatOut

class RainbowTable:
    m: float
    rainbows: List[Rainbow]
    edge_ray_p1_deg: float
    optimal_azimuth_deg: Optional[float]
    critical_angle_deg: Optional[float]
    critical_scattering_angle_deg: Optional[float]
    model: str

class MieResult:
    x: float
    m: complex
    angles_deg: FloatOut
    s1: ComplexOut
    s2: ComplexOut
    qext: float
    qsca: float
    qabs: float
    qback: float
    qpr: float
    g: float
    terms: int
    wiscombe_terms: int
    error_estimate: float
    tail_bound: float
    rounding_bound: float
    a: npt.NDArray[np.complex128]
    b: npt.NDArray[np.complex128]
    model: str
    def mueller(self) -> Dict[str, FloatOut]:
        """Mueller elements s11, s12, s33, s34 (Bohren & Huffman (4.77)) at the angles."""
    def phase_function(self) -> FloatOut:
        """(|S1|² + |S2|²)/(2π x² Q_sca) at the angles (integral over the sphere = 1)."""

class Efficiencies:
    x: FloatOut
    m: ComplexOut
    qext: FloatOut
    qsca: FloatOut
    qabs: FloatOut
    qback: FloatOut
    qpr: FloatOut
    g: FloatOut
    model: str

class DebyeResult:
    x: float
    m: complex
    angles_deg: FloatOut
    orders: List[int]
    s1: ComplexOut
    s2: ComplexOut
    remainder_s1: ComplexOut
    remainder_s2: ComplexOut
    diffraction_s1: Optional[ComplexOut]
    diffraction_s2: Optional[ComplexOut]
    reflection_s1: Optional[ComplexOut]
    reflection_s2: Optional[ComplexOut]
    terms: int
    model: str

class AiryResult:
    p: int
    m: float
    x: float
    rainbow_deg: float
    shift_deg: float
    width_deg: float
    angles_deg: FloatOut
    z: FloatOut
    s1: ComplexOut
    s2: ComplexOut
    s1_corrected: ComplexOut
    s2_corrected: ComplexOut
    error_par: FloatOut
    error_perp: FloatOut
    maxima: List[Dict[str, Any]]
    model: str

class ImagePeak:
    w: float
    intensity: float
    relative: float
    p: Optional[int]

class Image:
    theta_deg: float
    x: float
    m: complex
    half_aperture_deg: float
    window_deg: Tuple[float, float]
    w: npt.NDArray[np.float64]
    intensity: npt.NDArray[np.float64]
    intensity_par: npt.NDArray[np.float64]
    intensity_perp: npt.NDArray[np.float64]
    amplitude_par: npt.NDArray[np.complex128]
    amplitude_perp: npt.NDArray[np.complex128]
    orders: Dict[int, npt.NDArray[np.float64]]
    peaks: List[ImagePeak]
    quadrature_points: int
    amplitude_evaluations: int
    mie_terms: int
    error_estimate: float
    relative_error_estimate: float
    converged: bool
    model: str

def index(
    medium: str,
    wavelength_nm: Real,
    temperature_c: Optional[Real] = 20.0,
    surrounding: str = "air",
) -> RelativeIndex:
    """Refractive indices of medium and surrounding and m = n_particle / Re(n_surrounding) at the
    vacuum wavelength(s), temperature(s) broadcast."""

def sphere(
    diameter_mm: Real,
    wavelength_nm: Real,
    medium: str = "water-iapws",
    surrounding: str = "air",
    temperature_c: Optional[Real] = 20.0,
) -> Sphere:
    """Size parameter x and relative index m of a drop (or bubble) at a vacuum wavelength."""

def size_parameter(diameter_mm: Real, wavelength_nm: Real, n_surrounding: Optional[Real] = 1.0) -> FloatOut:
    """x = 2π a n_surrounding / λ_vacuum."""

def media() -> List[Tuple[str, str]]:
    """(name, description) of every refractive-index model."""

@overload
def orders(
    theta_deg: Real,
    wavelength_nm: Optional[Real] = None,
    *,
    elevation_deg: Optional[Real] = 0.0,
    side: str = "right",
    contact_angle_deg: Optional[float] = None,
    index: Optional[Real] = None,
    medium: str = "water-iapws",
    surrounding: str = "air",
    temperature_c: float = 20.0,
    pmax: int = 10,
    threshold: float = 1e-3,
    divergence_tolerance_deg: float = 0.1,
    as_arrays: Literal[False] = False,
) -> List[GlarePoint]: ...
@overload
def orders(
    theta_deg: Real,
    wavelength_nm: Optional[Real] = None,
    *,
    elevation_deg: Optional[Real] = 0.0,
    side: str = "right",
    contact_angle_deg: Optional[float] = None,
    index: Optional[Real] = None,
    medium: str = "water-iapws",
    surrounding: str = "air",
    temperature_c: float = 20.0,
    pmax: int = 10,
    threshold: float = 1e-3,
    divergence_tolerance_deg: float = 0.1,
    as_arrays: Literal[True],
) -> Dict[str, np.ndarray]: ...
def orders_wave(
    theta_deg: float,
    wavelength_nm: float,
    *,
    diameter_mm: float = 2.0,
    half_aperture_deg: float = 3.6,
    medium: str = "water-iapws",
    surrounding: str = "air",
    temperature_c: float = 20.0,
    pmax: int = 10,
    threshold: float = 1e-3,
    divergence_tolerance_deg: float = 0.1,
) -> Dict[str, Any]:
    """Per-order glare-point images at θ ranked by their peak, GO beside them (glare orders --wave)."""

def rainbow(
    p: Orders,
    wavelength_nm: Optional[Real] = None,
    *,
    index: Optional[Real] = None,
    medium: str = "water-iapws",
    surrounding: str = "air",
    temperature_c: float = 20.0,
) -> Rainbow:
    """The rainbow of order p ≥ 2 (arrays broadcast); GlareError if an order has none."""

def rainbows(
    wavelength_nm: Optional[float] = None,
    *,
    index: Optional[float] = None,
    pmax: int = 10,
    medium: str = "water-iapws",
    surrounding: str = "air",
    temperature_c: float = 20.0,
) -> RainbowTable:
    """Rainbows p = 2..pmax, edge ray, optimal azimuth and critical angles of one m."""

def mie(
    x: float,
    m: complex,
    angles_deg: Real,
    *,
    terms: Optional[int] = None,
    tolerance: Optional[float] = None,
    wiscombe: bool = False,
) -> MieResult:
    """Lorenz–Mie solution of one sphere at the scattering angles (degrees)."""

def efficiencies(
    x: Real,
    m: Complex,
    *,
    terms: Optional[int] = None,
    tolerance: Optional[float] = None,
    wiscombe: bool = False,
) -> Efficiencies:
    """Q_ext, Q_sca, Q_abs, Q_back, Q_pr, g of many spheres (x and m broadcast), in parallel."""

def debye(
    x: float,
    m: complex,
    angles_deg: Real,
    orders: Optional[Orders] = None,
    *,
    split_p0: bool = False,
) -> DebyeResult:
    """S1, S2 of the Debye orders p and of the remainder (orders + remainder = Mie)."""

@overload
def image(
    theta_deg: float,
    x: float,
    m: complex,
    half_aperture_deg: Optional[float] = None,
    w: Optional[npt.ArrayLike] = None,
    orders: Union[None, str, Sequence[int]] = None,
    *,
    tolerance: float = 1e-6,
    peak_floor: float = 1e-3,
    peak_separation: float = 0.05,
    aperture_mm: Optional[float] = None,
    distance_mm: Optional[float] = None,
    focal_length_mm: Optional[float] = None,
    f_number: Optional[float] = None,
) -> Image: ...
@overload
def image(
    theta_deg: npt.ArrayLike,
    x: float,
    m: complex,
    half_aperture_deg: Optional[float] = None,
    w: Optional[npt.ArrayLike] = None,
    orders: Union[None, str, Sequence[int]] = None,
    *,
    tolerance: float = 1e-6,
    peak_floor: float = 1e-3,
    peak_separation: float = 0.05,
    aperture_mm: Optional[float] = None,
    distance_mm: Optional[float] = None,
    focal_length_mm: Optional[float] = None,
    f_number: Optional[float] = None,
) -> List[Image]: ...

def default_scene() -> str:
    """The built-in scene (the paper's rig) as TOML text."""

def run_scene(
    scene: Union[None, str, "os.PathLike[str]"] = None,
    *,
    out: Union[None, str, "os.PathLike[str]"] = None,
) -> Dict[str, Any]:
    """Runs a scene (path, TOML text, or None for the paper rig) as `glare run` does; returns the
    report.json dict; with out=DIR also writes the report there."""

def study(study: Union[str, "os.PathLike[str]"]) -> Dict[str, Any]:
    """Computes a figure study (path or TOML text) and returns its result."""

def airy(p: int, m: float, x: float, angles_deg: Real, *, maxima: int = 3) -> AiryResult:
    """Airy theory of the rainbow of order p at the angles, with error estimates against Debye."""

def airy_ai(x: Real) -> Tuple[FloatOut, FloatOut]:
    """Ai(x) and Ai'(x)."""

def recommend(
    scene: Union[None, str, "os.PathLike[str]"] = None,
    *,
    alignment_tolerance_deg: float = 2.0,
    box_points: int = 21,
    elevation_curve_deg: Tuple[float, float] = (0.0, 60.0),
    elevation_step_deg: float = 0.5,
) -> Dict[str, Any]:
    """Where to put the lateral lights in (θ, Φ): the dict `glare recommend --json` prints."""

def ellipsoid_forward(
    aspect: float,
    rotation_deg: float = 0.0,
    *,
    scene: Union[None, str, "os.PathLike[str]"] = None,
    vertical_half_axis_mm: Optional[float] = None,
    contour_points: int = 360,
) -> Dict[str, Any]:
    """Glare points, Δ and contour of an ellipsoidal drop (paper Appendix A); contour_px is (N, 2)."""

def ellipsoid_delta(
    aspect: Real,
    rotation_deg: Real,
    *,
    scene: Union[None, str, "os.PathLike[str]"] = None,
    vertical_half_axis_mm: Optional[float] = None,
) -> Dict[str, Any]:
    """Δ and height per light over broadcast (A, φ); NaN where a light has no glare point."""

def ellipsoid_inverse(
    delta_px: Dict[str, Real],
    height_px: Optional[Dict[str, Real]] = None,
    *,
    scene: Union[None, str, "os.PathLike[str]"] = None,
    pixel_error_px: float = 0.5,
    aspect_max: float = 2.0,
    vertical_half_axis_mm: Optional[float] = None,
) -> Dict[str, Any]:
    """(A, φ) from measured Δ (one frame: the full result; arrays: one solution per frame)."""

def transfer_matrix(
    matrix: Union[str, "os.PathLike[str]", Dict[str, Any], npt.ArrayLike],
    *,
    lights: Optional[Sequence[str]] = None,
    channels: Optional[Sequence[str]] = None,
) -> Dict[str, Any]:
    """The transfer matrix T and its correction C (paper Eqs. 11–13), as the matrix file's dict."""

def correct_frame(
    frame: npt.NDArray[Any],
    matrix: Union[str, "os.PathLike[str]", Dict[str, Any], npt.ArrayLike],
    *,
    lights: Optional[Sequence[str]] = None,
    dark: Optional[Real] = None,
    saturation: Optional[int] = None,
    float: bool = False,
) -> Dict[str, Any]:
    """One image per light from an RGB frame (H, W, 3) uint8/uint16: l = C·(I − dark), mask, stats."""
