//! Aligned text tables for the terminal: the first column left-aligned, the others
//! right-aligned, columns separated by two spaces, widths in characters (not bytes).

use std::fmt::Write as _;

/// Return `header` and `rows` as aligned lines (each row as long as the header).
pub fn aligned(header: &[&str], rows: Vec<Vec<String>>) -> String {
    let widths: Vec<usize> = (0..header.len())
        .map(|i| {
            rows.iter()
                .map(|r| r[i].chars().count())
                .chain([header[i].chars().count()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let mut s = String::new();
    let cells = std::iter::once(header.iter().map(|h| String::from(*h)).collect()).chain(rows);
    for row in cells {
        let line: Vec<String> = row
            .iter()
            .zip(&widths)
            .enumerate()
            .map(|(i, (c, &w))| if i == 0 { format!("{c:<w$}") } else { format!("{c:>w$}") })
            .collect();
        let _ = writeln!(s, "{}", line.join("  ").trim_end());
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn first_column_left_others_right_in_chars() {
        let rows = vec![vec!["ab".to_owned(), "1".to_owned()], vec!["c".into(), "φ22".into()]];
        assert_eq!(aligned(&["x", "ω"], rows), "x     ω\nab    1\nc   φ22\n");
    }
}
