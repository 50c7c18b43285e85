#![no_main]
// dexgrasp::fuzzing::TARGETS["grasps"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("grasps").expect("target").run)(data);
});
