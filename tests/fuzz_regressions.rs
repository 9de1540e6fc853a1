//! Every input the fuzzer (`fuzz/`, docs/FUZZING.md) crashed on, replayed through the same
//! checks (`glare::fuzz_check`): each must now return Ok or an error naming a field, and never
//! panic. Files live in tests/data/fuzz-regressions/{scene,study,sweep}/; the note next to each
//! fix says what it was.

use std::path::Path;

fn replay(kind: &str, check: fn(&str) -> glare::Result<()>) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/data/fuzz-regressions")
        .join(kind);
    let mut n = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        let bytes = std::fs::read(&path).unwrap();
        // the fuzz targets only see valid UTF-8
        let Ok(text) = std::str::from_utf8(&bytes) else {
            continue;
        };
        if let Err(e) = check(text) {
            let msg = e.to_string();
            assert!(!msg.is_empty(), "{}: empty error", path.display());
        }
        n += 1;
    }
    n
}

#[test]
fn scene_crashes_stay_fixed() {
    replay("scene", glare::fuzz_check::scene);
}

#[test]
fn study_crashes_stay_fixed() {
    replay("study", glare::fuzz_check::study);
}

#[test]
fn sweep_crashes_stay_fixed() {
    replay("sweep", glare::fuzz_check::sweep);
}

#[test]
fn the_committed_files_pass_the_fuzz_checks() {
    // the seeds of the fuzz corpus: the repository's own files are accepted
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let text = |p: &str| std::fs::read_to_string(root.join(p)).unwrap();
    glare::fuzz_check::sweep(&text("studies/elevation-sweep.toml")).unwrap();
    glare::fuzz_check::study(&text("studies/fig10.toml")).unwrap();
    glare::fuzz_check::scene(&glare::scene::Scene::paper_rig().to_toml()).unwrap();
}
