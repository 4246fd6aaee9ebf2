//! Numbers in messages: [`Num`] displays an `f64` with the shortest digits that parse back
//! to exactly the same value, in plain decimals for `1e-5 ≤ |x| < 1e16` (and 0) and in
//! scientific notation otherwise — `0.1`, `1420`, `5.2715822444918015e-8`, `1e-300`, never a
//! 300-digit decimal. Every error message of this crate and of `hill-core` prints its
//! values this way, and the `hill` command line prints its numbers with it.

use core::fmt;

/// An `f64` displayed in shortest round-trip form (see the module documentation).
///
/// ```
/// use hill_ode::Num;
/// assert_eq!(Num(0.1).to_string(), "0.1");
/// assert_eq!(Num(5.2715822444918015e-8).to_string(), "5.2715822444918015e-8");
/// assert_eq!(Num(1e300).to_string(), "1e300");
/// assert_eq!(Num(-1420.0).to_string(), "-1420");
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if a == 0.0 || !x.is_finite() || (1e-5..1e16).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}
