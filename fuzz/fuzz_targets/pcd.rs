#![no_main]
// dexgrasp::fuzzing::TARGETS["pcd"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("pcd").expect("target").run)(data);
});
