//! Arbitrary bytes as a study file: parse, validate and plan must return Ok or an error, never
//! panic, hang or abort (the shared checks are in `glare::fuzz_check`).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = glare::fuzz_check::study(text);
    }
});
