#![no_main]
// dexgrasp::fuzzing::TARGETS["obj"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("obj").expect("target").run)(data);
});
