#![no_main]
// dexgrasp::fuzzing::TARGETS["parts"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("parts").expect("target").run)(data);
});
