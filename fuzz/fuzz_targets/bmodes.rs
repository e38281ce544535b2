#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| ffr_blade::fuzzing::bmodes(data));
