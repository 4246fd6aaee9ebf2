//! Fuzz the states CSV reader of `hill eval`: any bytes, no panic, failures are typed errors
//! that name a line of the input.
#![no_main]

use libfuzzer_sys::fuzz_target;

fn read(data: &[u8]) -> Result<(), hill_io::CsvError> {
    let mut r = hill_io::StatesReader::new(data, &["F_MTC", "flags"])?;
    while r.next_state()?.is_some() {}
    Ok(())
}

fuzz_target!(|data: &[u8]| {
    if let Err(e) = read(data) {
        let message = e.to_string();
        if let Some(line) = e.line() {
            let lines = data.iter().filter(|&&b| b == b'\n' || b == b'\r').count() as u64 + 1;
            assert!((1..=lines).contains(&line), "line {line} of {lines}: {message}");
        }
    }
});
