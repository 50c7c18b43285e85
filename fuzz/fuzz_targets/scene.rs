#![no_main]
// dexgrasp::fuzzing::TARGETS["scene"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("scene").expect("target").run)(data);
});
