#![no_main]
// dexgrasp::fuzzing::TARGETS["ply"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("ply").expect("target").run)(data);
});
