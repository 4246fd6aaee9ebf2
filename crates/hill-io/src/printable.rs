//! Echoing file contents in error messages: control characters (a NUL byte of a binary
//! file, an escape sequence) are written as Rust-style escapes so that a message is one
//! readable line and never drives the terminal.

use std::fmt;

/// `text` for an error message, control characters escaped (`\0`, `\t`, `\u{1b}`, …).
///
/// ```
/// assert_eq!(hill_io::printable("l_\0CE").to_string(), "l_\\0CE");
/// assert_eq!(hill_io::printable("ν_PEE\t1").to_string(), "ν_PEE\\t1");
/// ```
pub fn printable(text: &str) -> Printable<'_> {
    Printable(text)
}

/// A string displayed with its control characters escaped (see [`printable`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Printable<'a>(pub &'a str);

impl fmt::Display for Printable<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for c in self.0.chars() {
            match c {
                '\0' => f.write_str("\\0")?,
                c if c.is_control() => write!(f, "{}", c.escape_default())?,
                c => fmt::Write::write_char(f, c)?,
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::printable;

    #[test]
    fn control_characters_are_escaped_and_the_rest_kept() {
        assert_eq!(printable("a\0b\x01\r\n\x1b[31m").to_string(), "a\\0b\\u{1}\\r\\n\\u{1b}[31m");
        assert_eq!(printable("ΔU_SEE,nll `x` \\ é").to_string(), "ΔU_SEE,nll `x` \\ é");
        assert_eq!(printable("\u{7f}\u{85}").to_string(), "\\u{7f}\\u{85}");
    }
}
