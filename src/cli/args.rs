//! The clap argument groups the subcommands share: a light, a medium, a sphere, the GO index,
//! the drop and lens of a wave answer, and the cost controls (resolved by `glare::scene::input`).

use anyhow::Result;
use clap::Args;
use glare::scene::input::{self, MediaChoice, SphereSpec};
use glare::scene::paper;

pub use glare::scene::input::Sphere;

/// Where a lateral light stands besides its azimuth: elevation Φ and side (PHYSICS.md "Rig
/// geometry"); the scattering angle is then `cos Θ = cos θ cos Φ`.
#[derive(Args, Debug, Clone)]
pub struct LightArgs {
    /// Elevation Φ of the light above the horizontal plane, degrees (−90…90).
    #[arg(long, default_value_t = 0.0, allow_negative_numbers = true)]
    pub elevation: f64,
    /// Side of the camera axis the light stands on: right (+u) or left.
    #[arg(long, default_value = "right")]
    pub side: String,
}

impl LightArgs {
    /// The light at azimuth `azimuth_deg` (`--theta`), validated with the CLI's field names.
    pub fn position(&self, azimuth_deg: f64) -> Result<glare::geometry::LightPosition> {
        Ok(input::light(azimuth_deg, self.elevation, &self.side)?)
    }
}

/// Which particle and surrounding medium, or a relative index given directly.
#[derive(Args, Debug, Clone)]
pub struct MediumArgs {
    /// Refractive-index model of the particle (see `glare index --list`).
    #[arg(long, default_value = "water-iapws")]
    pub medium: String,
    /// Refractive-index model of the surrounding medium.
    #[arg(long, default_value = "air")]
    pub surrounding: String,
    /// Temperature in °C for temperature-dependent models.
    #[arg(long, default_value_t = 20.0, allow_negative_numbers = true)]
    pub temperature: f64,
}

impl MediumArgs {
    /// The media as the library takes them.
    pub fn media(&self) -> MediaChoice {
        MediaChoice {
            medium: self.medium.clone(),
            surrounding: self.surrounding.clone(),
            temperature_c: self.temperature,
        }
    }

    /// The real relative index for GO and where it came from (`--index`, or λ and the media).
    pub fn go_index(&self, index: Option<f64>, wavelength: Option<f64>) -> Result<(f64, String)> {
        Ok(self.media().go_index(index, wavelength)?)
    }
}

/// The real index for GO, from `--wavelength` and the media or `--index` directly, and the
/// highest order `--pmax` (shared by `glare orders` and `glare rainbow`).
#[derive(Args, Debug, Clone)]
pub struct GoIndexArgs {
    /// Vacuum wavelength in nm (with --medium/--surrounding).
    #[arg(long)]
    pub wavelength: Option<f64>,
    /// Real relative index m given directly (replaces --wavelength and the media).
    #[arg(long, conflicts_with = "wavelength")]
    pub index: Option<f64>,
    #[command(flatten)]
    pub medium: MediumArgs,
    /// Highest Debye order p.
    #[arg(long, default_value_t = glare::go::GoOptions::default().pmax)]
    pub pmax: u32,
}

impl GoIndexArgs {
    /// The real relative index and where it came from.
    pub fn go_index(&self) -> Result<(f64, String)> {
        self.medium.go_index(self.index, self.wavelength)
    }
}

/// The sphere: `--x/--m`, or `--diameter-mm/--wavelength` with the medium options (shared by
/// `glare mie`, `debye`, `image`, `convergence mie`).
#[derive(Args, Debug, Clone)]
pub struct SphereArgs {
    /// Size parameter x = 2πa/λ (instead of --diameter-mm/--wavelength).
    #[arg(long, allow_negative_numbers = true)]
    pub x: Option<f64>,
    /// Relative refractive index m = n+ki (k ≥ 0 absorbing), e.g. 1.3317+1e-8i (with --x).
    #[arg(long, allow_hyphen_values = true)]
    pub m: Option<String>,
    /// Droplet diameter in mm (with --wavelength and the medium options).
    #[arg(long, allow_negative_numbers = true)]
    pub diameter_mm: Option<f64>,
    /// Vacuum wavelength in nm (with --diameter-mm). With `glare image --spectrum` it is the
    /// nominal wavelength at which `x` is reported; the spectrum sets the wavelengths summed.
    #[arg(long, allow_negative_numbers = true)]
    pub wavelength: Option<f64>,
    #[command(flatten)]
    pub medium: MediumArgs,
}

impl SphereArgs {
    /// x and m from `--x/--m` or from `--diameter-mm/--wavelength` and the medium options.
    pub fn resolve(&self) -> Result<Sphere> {
        let spec = SphereSpec {
            x: self.x,
            m: self.m.clone(),
            diameter_mm: self.diameter_mm,
            wavelength_nm: self.wavelength,
            media: self.medium.media(),
        };
        Ok(spec.resolve()?)
    }
}

/// The drop and lens of a wave-optics answer (`orders --wave`, `convergence image`).
#[derive(Args, Debug, Clone)]
pub struct DropLensArgs {
    /// Droplet diameter in mm (of the wave answer).
    #[arg(long, default_value_t = paper::DIAMETER_MM)]
    pub diameter_mm: f64,
    /// Lens half-aperture angle b/l in degrees (of the wave answer).
    #[arg(long, default_value_t = paper::HALF_APERTURE_DEG)]
    pub half_aperture_deg: f64,
}

/// `--max-seconds` and `--quiet` of every command that can run long.
#[derive(Args, Debug, Clone)]
pub struct CostArgs {
    /// Refuse (exit 2) a run estimated above this many seconds, naming cheaper choices.
    #[arg(long)]
    pub max_seconds: Option<f64>,
    /// No estimate and no progress bar on stderr.
    #[arg(long)]
    pub quiet: bool,
}
