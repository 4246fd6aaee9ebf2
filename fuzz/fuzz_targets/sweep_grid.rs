//! Fuzz the sweep grid parsers (TOML axes and CSV rows): any bytes, no panic, failures are
//! typed errors.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let text = String::from_utf8_lossy(data);
    for parsed in [hill_io::parse_grid_toml(&text), hill_io::parse_grid_csv(&text)] {
        match parsed {
            Ok(grid) => assert!(!grid.is_empty() && grid.len() <= hill_io::MAX_RUNS),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
});
