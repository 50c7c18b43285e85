#![no_main]
// dexgrasp::fuzzing::TARGETS["safetensors"]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    (dexgrasp::fuzzing::target("safetensors").expect("target").run)(data);
});
