//! The `glare` command line: one small function per subcommand, all physics in the library.

mod cli;

use clap::{Parser, Subcommand};

#[derive(Parser)]
#[command(
    name = "glare",
    version,
    about = "Glare points, rainbows and Mie/Debye scattering for droplet and bubble imaging",
    long_about = "glare predicts where glare points of each scattering order appear on a droplet or \
bubble lit by coloured lights, from geometrical optics, Lorenz–Mie theory and its Debye series.\n\
Every command prints a table; --json prints one JSON object on stdout instead.\n\
Bad input exits with status 2 and one line on stderr."
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The main job: run a scene (default: the paper's rig) and write report and plots.
    #[command(after_help = "Example:\n  glare run --out glare-report")]
    Run(cli::run::RunArgs),
    /// Where to put the lateral lights in (θ, Φ) for a scene's (sessile) drop, with reasoning.
    #[command(
        after_help = "Examples:\n  glare recommend\n  glare recommend scene.toml --json\n  glare recommend --plot elevation.png --plot-uv camera.png"
    )]
    Recommend(cli::recommend::RecommendArgs),
    /// Refractive index of a medium, and relative to its surrounding.
    #[command(
        after_help = "Examples:\n  glare index --wavelength 632 --temperature 20 --json\n  glare index --list"
    )]
    Index(cli::index::IndexArgs),
    /// Glare points of every Debye order p at a scattering angle (geometrical optics).
    #[command(
        after_help = "Examples:\n  glare orders --theta 105 --wavelength 632 --json\n  glare orders --theta-range 80:160 --wavelength 632 --plot map.png"
    )]
    Orders(cli::orders::OrdersArgs),
    /// Rainbow angles for p ≥ 2, the p = 1 edge ray and the optimal azimuth.
    #[command(after_help = "Example:\n  glare rainbow --wavelength 632 --json")]
    Rainbow(cli::rainbow::RainbowArgs),
    /// Lorenz–Mie coefficients, efficiencies and amplitudes S1, S2.
    #[command(
        after_help = "Examples:\n  glare mie --x 9942 --m 1.3317+1e-8i --angles 90:150:0.01 --json\n  glare mie --diameter-mm 2 --wavelength 632 --angles 0,90,180"
    )]
    Mie(cli::mie::MieArgs),
    /// Debye-series orders p of S1, S2 (p = 0 reflection+diffraction, p chords inside).
    #[command(
        after_help = "Examples:\n  glare debye --x 1000 --m 1.3317 --orders 0,1,2,3 --angles 130:145:0.5 --json\n  glare debye --diameter-mm 0.1 --wavelength 632 --orders 0:7 --angles 60,120 --split-p0"
    )]
    Debye(cli::debye::DebyeArgs),
    /// Glare-point image of a droplet through a lens (van de Hulst–Wang, paper Eq. 4).
    #[command(
        after_help = "Examples:\n  glare image --theta 95 --diameter-mm 2 --wavelength 632 --half-aperture-deg 3.6 --json\n  glare image --theta 135 --diameter-mm 2 --wavelength 632 --orders 0,2,3 --plot img.png\n  glare image --theta 95 --diameter-mm 2 --spectrum references/spectra/red_632.csv"
    )]
    Image(cli::image::ImageArgs),
    /// A figure described as data: glare-point images per panel, plot + JSON summary.
    #[command(after_help = "Example:\n  glare study studies/fig10.toml --out plots")]
    Study(cli::study::StudyArgs),
    /// Ellipsoidal drop (paper Appendix A): glare points forward, (A, φ) inverse, Figs. 15/17 sweep.
    #[command(
        after_help = "Examples:\n  glare ellipsoid forward --aspect 1.25 --rotation-deg 30 --json\n  glare ellipsoid inverse --delta-red 61.9 --delta-green -36.7 --pixel-error 0.5\n  glare ellipsoid sweep --aspect 1.0:1.4:0.05 --rotation 0:180:1 --plot fig17.png --lights red"
    )]
    Ellipsoid(cli::ellipsoid::EllipsoidArgs),
    /// Error against number of terms / run time.
    #[command(after_help = "Example:\n  glare convergence mie --x 1000 --m 1.33 --plot conv.png")]
    Convergence(cli::convergence::ConvergenceArgs),
    /// Synthetic RGB frames of the rig as its camera records them, with a truth file per frame.
    #[command(
        after_help = "Examples:\n  glare render --out frames\n  glare render --out seq --frames 12 --aspect 1.25 --rotation-deg 0:165 --elevation-deg 45 --azimuth-deg 95"
    )]
    Render(cli::render::RenderArgs),
    /// Measure recordings: contour, glare points per light, Δ, (A, φ), flags, per frame.
    #[command(after_help = "Example:\n  glare measure --input frames --out measured --json")]
    Measure(cli::measure::MeasureArgs),
    /// Colour crosstalk matrix T from LED spectra and camera curves (ASC, paper Eqs. 11–13).
    #[command(
        after_help = "Example:\n  glare crosstalk --lights blue=references/spectra/blue_455.csv,green=references/spectra/green_521.csv,red=references/spectra/red_632.csv --camera references/spectra/camera_rgb.csv --lens references/spectra/lens_apo.csv --out T.json"
    )]
    Crosstalk(cli::crosstalk::CrosstalkArgs),
    /// Crosstalk matrix from calibration frames, one recording per light (ISC).
    #[command(
        after_help = "Example:\n  glare calibrate --light blue=cal/blue --light green=cal/green --light red=cal/red --percentile 99.9 --out T.json"
    )]
    Calibrate(cli::calibrate::CalibrateArgs),
    /// Separate recorded RGB frames into one image per light, with clipping masks.
    #[command(
        after_help = "Example:\n  glare correct --matrix T.json --input recording/ --output corrected/ --dark 64 --resume"
    )]
    Correct(cli::correct::CorrectArgs),
    /// Mean channel intensities before/after correction per frame, one light on (paper Fig. 6).
    #[command(
        name = "crosstalk-metric",
        after_help = "Example:\n  glare crosstalk-metric --matrix T.json --input green-only/ --light green --plot fig6.png"
    )]
    CrosstalkMetric(cli::crosstalk_metric::CrosstalkMetricArgs),
    /// Spread of n, rainbows, the p = 1 edge and θ_opt over an LED band (paper section 4.3).
    #[command(
        after_help = "Example:\n  glare dispersion --spectrum references/spectra/red_632.csv --json"
    )]
    Dispersion(cli::dispersion::DispersionArgs),
    /// Speed benchmarks (best of 3) for peer-timing scripts.
    #[command(after_help = "Example:\n  glare bench mie --json")]
    Bench(cli::bench::BenchArgs),
}

fn main() {
    // Let `glare … | head` end quietly: restore the default SIGPIPE action that Rust's runtime
    // ignores (otherwise println! panics on a closed pipe).
    #[cfg(unix)]
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let cli = Cli::parse();
    let result = match cli.command {
        Command::Run(args) => cli::run::run(args),
        Command::Recommend(args) => cli::recommend::run(args),
        Command::Index(args) => cli::index::run(args),
        Command::Orders(args) => cli::orders::run(args),
        Command::Rainbow(args) => cli::rainbow::run(args),
        Command::Mie(args) => cli::mie::run(args),
        Command::Convergence(args) => cli::convergence::run(args),
        Command::Debye(args) => cli::debye::run(args),
        Command::Image(args) => cli::image::run(args),
        Command::Bench(args) => cli::bench::run(args),
        Command::Render(args) => cli::render::run(args),
        Command::Measure(args) => cli::measure::run(args),
        Command::Study(args) => cli::study::run(args),
        Command::Crosstalk(args) => cli::crosstalk::run(args),
        Command::Calibrate(args) => cli::calibrate::run(args),
        Command::Correct(args) => cli::correct::run(args),
        Command::CrosstalkMetric(args) => cli::crosstalk_metric::run(args),
        Command::Dispersion(args) => cli::dispersion::run(args),
        Command::Ellipsoid(args) => cli::ellipsoid::run(args),
    };
    if let Err(err) = result {
        eprintln!("error: {err:#}");
        std::process::exit(2);
    }
}
