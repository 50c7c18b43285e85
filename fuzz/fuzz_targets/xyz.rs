#![no_main]
// dexgrasp::fuzzing::TARGETS["xyz"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("xyz").expect("target").run)(data);
});
