//! One validator per quantity (`glare::scene::limits`): scene files, study files, sweep files and
//! the library entry points the CLI calls refuse the same values with the same message, each
//! naming its own field and the value.

use glare::error::GlareError;
use glare::glare::{w_grid, ImageSetup, Lens};
use glare::scene::Scene;
use glare::study::sweep::{Sweep, SweepFile};
use glare::study::StudyFile;

/// (field, value, allowed) of an InvalidInput error.
fn parts(e: GlareError) -> (String, String, String) {
    match e {
        GlareError::InvalidInput {
            field,
            value,
            allowed,
        } => (field, value, allowed),
        other => panic!("not an InvalidInput: {other}"),
    }
}

/// The paper rig as TOML with `key = value` set in `table` (`""` for the top level), with
/// temperature-independent media so only the limits decide.
fn scene_with(table: &str, key: &str, value: &str) -> Result<Scene, GlareError> {
    let mut v: toml::Table = toml::from_str(&Scene::paper_rig().to_toml()).unwrap();
    v["droplet"]["medium"] = toml::Value::String("constant:1.33".into());
    v["surrounding"] = toml::Value::String("vacuum".into());
    let parsed: toml::Value = toml::from_str(&format!("x = {value}")).unwrap();
    let new = parsed["x"].clone();
    match table {
        "" => v[key] = new,
        "lights" => v["lights"][0][key] = new,
        t => v[t][key] = new,
    }
    Scene::from_toml(&toml::to_string(&v).unwrap(), "scene.toml")
}

fn study_with(key: &str, value: &str) -> Result<StudyFile, GlareError> {
    let mut text = String::from("name = \"s\"\n");
    for (k, v) in [
        ("wavelength_nm", "632.0"),
        ("medium", "\"constant:1.33\""),
        ("surrounding", "\"vacuum\""),
        (key, value),
    ] {
        if k != key || v == value {
            text += &format!("{k} = {v}\n");
        }
    }
    StudyFile::from_toml_str(&(text + "[[panel]]\ntheta0_deg = 95.0\n"), "study.toml")
}

fn sweep_with(key: &str, value: &str) -> Result<Sweep, GlareError> {
    let text = format!("name = \"s\"\n[sweep]\n{key} = {value}\n[outputs]\nglare_points = true\n");
    let file = SweepFile::from_toml_str(&text, "sweep.toml")?;
    let scene = scene_with("", "temperature_c", "20.0").unwrap();
    Sweep::new(file, scene)
}

/// All errors carry the same `allowed` text and the value, each naming its own field.
fn same_refusal(cases: Vec<(Result<(), GlareError>, &str)>, value: &str) -> String {
    let mut allowed_seen: Option<String> = None;
    for (result, field) in cases {
        let (f, v, allowed) = parts(result.expect_err(field));
        assert_eq!(f, field);
        assert_eq!(v, value, "{field}");
        match &allowed_seen {
            None => allowed_seen = Some(allowed),
            Some(a) => assert_eq!(&allowed, a, "{field}"),
        }
    }
    allowed_seen.unwrap()
}

#[test]
fn temperature_has_one_range_in_scenes_studies_sweeps_and_media() {
    for bad in ["600", "-60"] {
        let allowed = same_refusal(
            vec![
                (
                    scene_with("", "temperature_c", bad).map(drop),
                    "temperature_c",
                ),
                (study_with("temperature_c", bad).map(drop), "temperature_c"),
                (
                    sweep_with("temperature_c", &format!("[{bad}.0]")).map(drop),
                    "sweep.temperature_c[0]",
                ),
                (
                    glare::scene::Media::resolve("vacuum", "vacuum", &[bad.parse().unwrap()])
                        .map(drop),
                    "temperature_c",
                ),
            ],
            bad,
        );
        assert_eq!(allowed, "a number in [-50, 500]");
    }
    // 450 °C: the study files once stopped at 400; every file accepts it now
    assert!(scene_with("", "temperature_c", "450.0").is_ok());
    assert!(study_with("temperature_c", "450.0").is_ok());
    assert!(sweep_with("temperature_c", "[450.0]").is_ok());
}

#[test]
fn size_wavelength_aperture_and_angles_are_refused_alike() {
    let allowed = same_refusal(
        vec![
            (
                scene_with("droplet", "diameter_mm", "0.0").map(drop),
                "droplet.diameter_mm",
            ),
            (study_with("diameter_mm", "0.0").map(drop), "diameter_mm"),
            (
                sweep_with("diameter_mm", "[0.0]").map(drop),
                "sweep.diameter_mm[0]",
            ),
        ],
        "0",
    );
    assert!(allowed.contains("diameter"), "{allowed}");
    same_refusal(
        vec![
            (
                scene_with("lights", "peak_nm", "5.0").map(drop),
                "lights[0].peak_nm",
            ),
            (
                study_with("wavelength_nm", "5.0").map(drop),
                "wavelength_nm",
            ),
            (
                sweep_with("wavelength_nm", "[5.0]").map(drop),
                "sweep.wavelength_nm[0]",
            ),
        ],
        "5",
    );
    same_refusal(
        vec![
            (
                scene_with("camera", "half_aperture_deg", "90.0").map(drop),
                "camera.half_aperture_deg",
            ),
            (
                study_with("half_aperture_deg", "90.0").map(drop),
                "half_aperture_deg",
            ),
            // what glare image --half-aperture-deg builds
            (
                Lens::HalfAngleDeg(90.0).half_angle_rad().map(drop),
                "half_aperture_deg",
            ),
        ],
        "90",
    );
    same_refusal(
        vec![
            (
                scene_with("lights", "azimuth_deg", "190.0").map(drop),
                "lights[0].azimuth_deg",
            ),
            (
                sweep_with("azimuth_deg", "[190.0]").map(drop),
                "sweep.azimuth_deg[0]",
            ),
        ],
        "190",
    );
    same_refusal(
        vec![
            (
                scene_with("lights", "elevation_deg", "95.0").map(drop),
                "lights[0].elevation_deg",
            ),
            (
                sweep_with("elevation_deg", "[95.0]").map(drop),
                "sweep.elevation_deg[0]",
            ),
        ],
        "95",
    );
    let allowed = same_refusal(
        vec![
            (
                scene_with("droplet", "contact_angle_deg", "180.0").map(drop),
                "droplet.contact_angle_deg",
            ),
            (
                sweep_with("contact_angle_deg", "[180.0]").map(drop),
                "sweep.contact_angle_deg[0]",
            ),
        ],
        "180",
    );
    assert!(allowed.contains("(0, 180)"), "{allowed}");
}

#[test]
fn grids_orders_and_tolerances_share_their_validators() {
    // a grid running backwards: the scene's order map, a study's w grid, a sweep range and the
    // w grid of glare image all name their stop
    let allowed = same_refusal(
        vec![
            (
                scene_with("study", "map_theta_deg", "[100.0, 90.0, 1.0]").map(drop),
                "study.map_theta_deg stop",
            ),
            (
                sweep_with("azimuth_deg", "{ start = 100.0, stop = 90.0, step = 1.0 }").map(drop),
                "sweep.azimuth_deg stop",
            ),
            (w_grid(100.0, 90.0, 1.0).map(drop), "w stop"),
        ],
        "90",
    );
    assert_eq!(allowed, ">= start 100");
    let (field, _, allowed) =
        parts(study_with("w", "{ start = 100.0, stop = 90.0, step = 1.0 }").unwrap_err());
    assert_eq!(
        (field.as_str(), allowed.as_str()),
        ("w.stop", ">= start 100")
    );
    // a zero step
    same_refusal(
        vec![
            (
                scene_with("study", "map_theta_deg", "[80.0, 90.0, 0.0]").map(drop),
                "study.map_theta_deg step",
            ),
            (w_grid(0.0, 1.0, 0.0).map(drop), "w step"),
        ],
        "0",
    );
    // orders above the study limit: a study file and glare image --orders
    same_refusal(
        vec![
            (study_with("orders", "[0, 51]").map(drop), "orders"),
            (
                glare::study::image::parse_orders("0,51").map(drop),
                "orders",
            ),
        ],
        "51",
    );
    // the quadrature tolerance of a study and of glare image --tolerance
    let mut setup = ImageSetup::new(100.0, 95.0, Lens::HalfAngleDeg(3.6));
    setup.tolerance = 1.5;
    same_refusal(
        vec![
            (study_with("tolerance", "1.5").map(drop), "tolerance"),
            (
                glare::glare::glare_image(
                    &setup,
                    &glare::glare::FnAmplitudes(|_| {
                        (
                            num_complex::Complex64::new(1.0, 0.0),
                            num_complex::Complex64::new(1.0, 0.0),
                        )
                    }),
                )
                .map(drop),
                "tolerance",
            ),
        ],
        "1.5",
    );
    // visibility threshold: the scene's study table and a study file
    same_refusal(
        vec![
            (
                scene_with("study", "visibility_threshold", "0.0").map(drop),
                "study.visibility_threshold",
            ),
            (
                study_with("visibility_threshold", "0.0").map(drop),
                "visibility_threshold",
            ),
        ],
        "0",
    );
}

#[test]
fn image_and_debye_orders_share_one_syntax() {
    use glare::scene::text;
    use glare::study::image::parse_orders;
    assert_eq!(parse_orders("0:3,7").unwrap(), vec![0, 1, 2, 3, 7]);
    assert_eq!(parse_orders("3,0,3").unwrap(), vec![0, 3]);
    assert_eq!(parse_orders("all").unwrap(), (0..=7).collect::<Vec<_>>());
    assert_eq!(
        parse_orders("0:4").unwrap(),
        text::orders("orders", "0:4", 50).unwrap()
    );
    for bad in ["", "a", "3:1", "0:99999999999", "-1", "1.5"] {
        let msg = parse_orders(bad).unwrap_err().to_string();
        assert!(msg.contains("orders"), "{bad}: {msg}");
    }
}

#[test]
fn the_default_w_range_text_is_the_default_grid() {
    let parsed = glare::study::image::parse_w_range(glare::glare::DEFAULT_W_RANGE).unwrap();
    let grid = glare::glare::default_w_grid();
    assert_eq!(parsed.len(), grid.len());
    assert!(parsed.iter().zip(&grid).all(|(a, b)| (a - b).abs() < 1e-12));
}
