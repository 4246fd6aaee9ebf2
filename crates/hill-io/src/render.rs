//! Writing the complete parameter file.

use std::fmt::Write as _;

use hill_core::{ArmParams, ArmScenario, MuscleParams};

use crate::keys::{ARM_KEYS, MUSCLE_KEYS};

const HEADER: &str = "\
# Parameters of the Haeufle et al. (2014) muscle model and the elbow-arm scenario.
# Every section and every key is optional: what is left out keeps its default.
# Units are SI unless a key says otherwise (angles in degrees).

";

/// Width of `key = value` before the comment.
const COMMENT_COLUMN: usize = 28;

/// Return the complete parameter file for `s`: `[flexor]`, `[extensor]` and `[arm]` with
/// every key and a comment (symbol, unit) per key.
///
/// Numbers are written so that [`crate::parse_params`] reads back exactly the same `f64`
/// (shortest round-trip digits; integral values keep a `.0`).
pub fn render_params(s: &ArmScenario) -> String {
    let mut out = String::from(HEADER);
    out += &render_muscle("flexor", &s.flexor);
    out.push('\n');
    out += &render_muscle("extensor", &s.extensor);
    out.push('\n');
    out += &render_arm(&s.arm);
    out
}

/// Return one muscle's section `[name]` (`name` is `flexor` or `extensor`) with every key.
pub fn render_muscle(name: &str, p: &MuscleParams) -> String {
    let mut out = format!("[{name}]\n");
    for (key, doc) in MUSCLE_KEYS {
        if let Some(v) = p.get(key) {
            push_line(&mut out, key, &number(v), doc);
        }
    }
    out
}

fn render_arm(a: &ArmParams) -> String {
    let mut out = String::from("[arm]\n");
    for (key, doc) in ARM_KEYS {
        let value = match key {
            "activation" => format!("\"{}\"", a.activation.name()),
            "geometry" => format!("\"{}\"", a.geometry.name()),
            "flex_lmtc" => array(&a.flex_lmtc),
            "ext_lmtc" => array(&a.ext_lmtc),
            _ => match a.get(key) {
                Some(v) => number(v),
                None => continue,
            },
        };
        push_line(&mut out, key, &value, doc);
    }
    out
}

fn push_line(out: &mut String, key: &str, value: &str, doc: &str) {
    let assignment = format!("{key} = {value}");
    let _ = writeln!(out, "{assignment:<COMMENT_COLUMN$} # {doc}");
}

fn array(c: &[f64]) -> String {
    let items: Vec<String> = c.iter().map(|&x| number(x)).collect();
    format!("[{}]", items.join(", "))
}

/// Format `x` as a TOML float that parses back to exactly `x`.
pub(crate) fn number(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf" } else { "-inf" }.into();
    }
    let mut s = hill_core::Num(x).to_string();
    if !s.contains(['.', 'e']) {
        s.push_str(".0");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::number;

    #[test]
    fn numbers_round_trip_and_stay_floats() {
        for x in [1420.0, 0.092, -0.00396, 1.373e-4, 5.27e4, 1e-300, 1e300, -0.0, 0.1 + 0.2] {
            let s = number(x);
            assert!(s.contains(['.', 'e']), "{s}");
            assert_eq!(s.parse::<f64>().unwrap().to_bits(), x.to_bits(), "{s}");
        }
        assert_eq!(number(1420.0), "1420.0");
        assert_eq!(number(f64::INFINITY), "inf");
    }
}
