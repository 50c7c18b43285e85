#![no_main]
// dexgrasp::fuzzing::TARGETS["npy"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("npy").expect("target").run)(data);
});
