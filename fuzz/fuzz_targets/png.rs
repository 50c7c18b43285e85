#![no_main]
// dexgrasp::fuzzing::TARGETS["png"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("png").expect("target").run)(data);
});
