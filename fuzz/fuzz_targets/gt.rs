#![no_main]
// dexgrasp::fuzzing::TARGETS["gt"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("gt").expect("target").run)(data);
});
