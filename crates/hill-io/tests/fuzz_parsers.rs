//! Generated inputs through every parser's public entry point (TOML parameter file, states
//! CSV, sweep grid in both formats — the same ones the `cargo fuzz` targets in `fuzz/`
//! call — and the driven-simulation parameter file and signals CSV of `hill drive`): arbitrary bytes and syntax-heavy near-misses never
//! panic, and every failure is a typed error whose message names its line when it has one.
//!
//! The committed fuzz corpus (`fuzz/corpus/<target>/`) also runs through the same entry
//! points here, so that every input the fuzzer once found interesting stays a test.

use std::path::Path;

use hill_core::ArmScenario;
use hill_io::{CsvError, StatesReader};
use proptest::prelude::*;

/// Read a whole states file; return the number of states or the first error.
fn read_states(bytes: &[u8]) -> Result<usize, CsvError> {
    let mut r = StatesReader::new(bytes, &["F_MTC", "flags"])?;
    let mut n = 0;
    while r.next_state()?.is_some() {
        n += 1;
    }
    Ok(n)
}

fn check_params(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    if let Err(e) = hill_io::parse_params(&text, &ArmScenario::default()) {
        assert!(!e.to_string().is_empty());
    }
}

fn check_grid(bytes: &[u8]) {
    let text = String::from_utf8_lossy(bytes);
    for parsed in [hill_io::parse_grid_toml(&text), hill_io::parse_grid_csv(&text)] {
        match parsed {
            Ok(grid) => assert!(!grid.is_empty() && grid.len() <= hill_io::MAX_RUNS),
            Err(e) => {
                let lines = text.bytes().filter(|&b| b == b'\n' || b == b'\r').count() + 1;
                assert!(e.line().is_none_or(|l| (1..=lines).contains(&l)), "{e:?}");
                assert!(!e.to_string().is_empty());
            }
        }
    }
}

fn check_states(bytes: &[u8]) {
    if let Err(e) = read_states(bytes) {
        let message = e.to_string();
        if let Some(line) = e.line() {
            assert!(message.starts_with(&format!("line {line}: ")), "{message}");
            let lines = bytes.iter().filter(|&&b| b == b'\n' || b == b'\r').count() as u64 + 1;
            assert!((1..=lines).contains(&line), "line {line} of {lines}: {message}");
        }
    }
}

fn check_driven_params(bytes: &[u8]) {
    if let Err(e) = hill_io::parse_driven_params(&String::from_utf8_lossy(bytes)) {
        assert!(!e.to_string().is_empty());
    }
}

fn check_signals(bytes: &[u8]) {
    if let Err(e) = hill_io::signals::Signals::from_bytes(bytes) {
        assert!(!e.to_string().is_empty());
    }
}

/// Syntax-heavy text: the characters that CSV and TOML parsers branch on.
fn near_miss() -> impl Strategy<Value = String> {
    proptest::string::string_regex("[a-zA-Z_0-9.,\"#=\\[\\] \n\r\t+-]{0,300}").unwrap()
}

const HEADER: &str = "l_CE,l_MTC,dot_l_MTC,q,muscle\n";
const PARAMS_HEAD: &str = "[flexor]\nF_max = 1500\n[arm]\n";
const DRIVEN_HEAD: &str = "[muscle]\nF_max = 1500\n[energy]\n";
const SIGNALS_HEAD: &str = "t,l_mtc,u\n0,0.3,0.1\n";

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn params_file_parser_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check_params(&bytes);
    }

    #[test]
    fn params_file_parser_near_misses(text in near_miss()) {
        check_params(format!("{PARAMS_HEAD}{text}").as_bytes());
        check_params(text.as_bytes());
    }

    #[test]
    fn states_reader_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check_states(&bytes);
        check_states(&[HEADER.as_bytes(), &bytes].concat());
    }

    #[test]
    fn states_reader_near_misses(text in near_miss()) {
        check_states(format!("{HEADER}{text}").as_bytes());
    }

    #[test]
    fn driven_params_parser_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check_driven_params(&bytes);
    }

    #[test]
    fn driven_params_parser_near_misses(text in near_miss()) {
        check_driven_params(format!("{DRIVEN_HEAD}{text}").as_bytes());
    }

    #[test]
    fn signals_reader_never_panics(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check_signals(&bytes);
        check_signals(&[&[0x1f, 0x8b][..], &bytes].concat());
    }

    #[test]
    fn signals_reader_near_misses(text in near_miss()) {
        check_signals(format!("{SIGNALS_HEAD}{text}").as_bytes());
    }

    #[test]
    fn grid_parsers_never_panic(bytes in proptest::collection::vec(any::<u8>(), 0..400)) {
        check_grid(&bytes);
    }

    #[test]
    fn grid_parsers_near_misses(text in near_miss()) {
        check_grid(format!("q_flex,I,model\n{text}").as_bytes());
        check_grid(format!("q_flex = [0.5]\n{text}").as_bytes());
    }
}

/// Run `check` on every file of `fuzz/corpus/<target>` (the committed corpus).
fn corpus(target: &str, check: fn(&[u8])) -> usize {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fuzz/corpus").join(target);
    let Ok(entries) = std::fs::read_dir(&dir) else {
        // The published crate has no fuzz corpus; the repository's tests always do.
        return 0;
    };
    let mut n = 0;
    for entry in entries {
        let path = entry.unwrap().path();
        check(&std::fs::read(&path).unwrap());
        n += 1;
    }
    n
}

#[test]
fn the_committed_fuzz_corpus_runs_through_the_same_entry_points() {
    corpus("params_toml", check_params);
    corpus("states_csv", check_states);
    corpus("sweep_grid", check_grid);
}
