//! Every input the fuzzer (`fuzz/`, docs/FUZZING.md) crashed on, replayed through the same
//! checks (`glare::fuzz_check`): each must now return Ok or an error naming a field, and never
//! panic. Files live in tests/data/fuzz-regressions/{scene,study,sweep}/; the note next to each
//! fix says what it was.

use std::path::Path;

/// One of `glare::fuzz_check`'s checks.
type Check = fn(&str) -> glare::Result<()>;

fn replay(kind: &str, check: Check) -> usize {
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

/// Replays the byte inputs of the structured target (`scene_values`, not text).
#[test]
fn scene_values_crashes_stay_fixed() {
    let dir =
        Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/data/fuzz-regressions/scene_values");
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().is_some_and(|e| e == "md") {
            continue;
        }
        if let Err(e) = glare::fuzz_check::scene_values(&std::fs::read(&path).unwrap()) {
            assert!(!e.to_string().is_empty(), "{}: empty error", path.display());
        }
    }
}

/// A fast version of the structured fuzz target in the default suite: pseudo-random bytes
/// (a fixed-seed xorshift) give scenes across the validator's edges; each returns Ok or an
/// error, and enough of them are valid that the planning and GO paths really run.
#[test]
fn structured_scenes_from_pseudorandom_bytes_plan_or_refuse() {
    let mut state = 0x9e37_79b9_7f4a_7c15u64;
    let mut next = || {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        state
    };
    let (mut accepted, mut refused) = (0, 0);
    for _ in 0..400 {
        // sparse bytes: most draws keep the rig's value, so some scenes stay valid
        let bytes: Vec<u8> = (0..160)
            .map(|_| {
                let r = next();
                if r % 16 == 0 {
                    (r >> 8) as u8
                } else {
                    0
                }
            })
            .collect();
        match glare::fuzz_check::scene_values(&bytes) {
            Ok(()) => accepted += 1,
            Err(e) => {
                assert!(!e.to_string().is_empty());
                refused += 1;
            }
        }
    }
    assert!(
        accepted >= 20 && refused >= 20,
        "{accepted} accepted, {refused} refused"
    );
    // no bytes at all: the paper rig itself
    glare::fuzz_check::scene_values(&[]).unwrap();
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

/// How deep a local fuzz corpus goes: inputs accepted (parsed, validated and planned) against
/// refused. `cargo test --test fuzz_regressions -- --ignored --nocapture` after a fuzz run.
#[test]
#[ignore = "needs a local fuzz/corpus (docs/FUZZING.md)"]
fn corpus_depth() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR")).join("fuzz/corpus");
    let checks: [(&str, Check); 3] = [
        ("scene", glare::fuzz_check::scene),
        ("study", glare::fuzz_check::study),
        ("sweep", glare::fuzz_check::sweep),
    ];
    for (kind, check) in checks {
        let (mut ok, mut refused) = (0, 0);
        for entry in std::fs::read_dir(root.join(kind)).into_iter().flatten() {
            let bytes = std::fs::read(entry.unwrap().path()).unwrap();
            match std::str::from_utf8(&bytes).map(check) {
                Ok(Ok(())) => ok += 1,
                _ => refused += 1,
            }
        }
        eprintln!("{kind}: {ok} accepted and planned, {refused} refused");
    }
    let (mut ok, mut refused) = (0, 0);
    for entry in std::fs::read_dir(root.join("scene_values"))
        .into_iter()
        .flatten()
    {
        let bytes = std::fs::read(entry.unwrap().path()).unwrap();
        match glare::fuzz_check::scene_values(&bytes) {
            Ok(()) => ok += 1,
            Err(_) => refused += 1,
        }
    }
    eprintln!("scene_values: {ok} accepted, planned and placed, {refused} refused");
}
