//! cargo fuzz target `redundancy`: see `planarik_fuzz::redundancy` (fuzz/src/redundancy.rs) for the properties.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| planarik_fuzz::redundancy::run(data));
