//! Fuzz the TOML parameter file parser: any bytes, no panic, failures are typed errors.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    if let Err(e) = hill_io::parse_params(&text, &hill_core::ArmScenario::default()) {
        assert!(!e.to_string().is_empty());
    }
});
