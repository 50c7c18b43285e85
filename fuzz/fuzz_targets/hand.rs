#![no_main]
// dexgrasp::fuzzing::TARGETS["hand"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("hand").expect("target").run)(data);
});
