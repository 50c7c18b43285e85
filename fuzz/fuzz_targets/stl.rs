#![no_main]
// dexgrasp::fuzzing::TARGETS["stl"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("stl").expect("target").run)(data);
});
