#![no_main]
// dexgrasp::fuzzing::TARGETS["config"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("config").expect("target").run)(data);
});
