//! CSV cells: quoting a field that needs it (RFC 4180) and writing a summary metric
//! (exact number, count, flag names joined by `|`, or an empty cell when missing).

use hill_core::arm::Metric;

use super::num;

/// Return `field` quoted as CSV needs it.
pub fn field(field: &str) -> String {
    if field.contains([',', '"', '\n', '\r']) {
        format!("\"{}\"", field.replace('"', "\"\""))
    } else {
        field.to_owned()
    }
}

/// Return a metric as a CSV cell (empty when missing).
pub fn metric_cell(m: Metric) -> String {
    match m {
        Metric::Real(x) => num(x),
        Metric::Missing => String::new(),
        Metric::Count(n) => n.to_string(),
        Metric::Flags(f) => f.to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_fields_are_quoted_when_needed() {
        assert_eq!(field("plain"), "plain");
        assert_eq!(field("a, \"b\""), "\"a, \"\"b\"\"\"");
    }
}
