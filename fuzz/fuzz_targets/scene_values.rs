//! Structured scenes: the bytes choose a value for every number, flag, name and list length of
//! the paper rig (`glare::fuzz_check::scene_values`), so each input is well-formed TOML that
//! reaches validation, planning and the GO glare-point placement.
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    let _ = glare::fuzz_check::scene_values(data);
});
