//! cargo fuzz target `solve`: see `planarik_fuzz::solve` (fuzz/src/solve.rs) for the properties.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| planarik_fuzz::solve::run(data));
