#![no_main]
// dexgrasp::fuzzing::TARGETS["set"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("set").expect("target").run)(data);
});
