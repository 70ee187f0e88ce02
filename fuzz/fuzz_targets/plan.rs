//! cargo fuzz target `plan`: see `planarik_fuzz::plan` (fuzz/src/plan.rs) for the properties.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| planarik_fuzz::plan::run(data));
