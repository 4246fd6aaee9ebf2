//! [`Flags`]: the numerical corner cases one MTC evaluation met (clamped discriminants of
//! Eq. 19, a vanishing `C_2` of Eq. 17, …), as a bit set with names for display.

use core::fmt;

/// Numerical corner cases met during one evaluation (a bit set).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub struct Flags(u8);

impl Flags {
    /// No corner case.
    pub const NONE: Flags = Flags(0);
    /// Concentric discriminant `C_1² − 4 C_2 C_0 < 0`; `l̇_CE` set to 0 as the authors' code does.
    pub const CONCENTRIC_DISCRIMINANT_CLAMPED: Flags = Flags(1);
    /// Eccentric discriminant negative; `l̇_CE` set to 0 as the authors' code does.
    pub const ECCENTRIC_DISCRIMINANT_CLAMPED: Flags = Flags(2);
    /// `C_2` is round-off relative to its terms: the authors' `/(2 C_2)` would divide by ~0.
    /// The finite root is taken from the cancellation-free form `2 C_0 / (−C_1 ∓ √D)`.
    pub const C2_NEAR_ZERO: Flags = Flags(4);
    /// The eccentric (`+`) root came out negative; kept, as in the authors' code.
    pub const ECCENTRIC_ROOT_NEGATIVE: Flags = Flags(8);

    const NAMED: [(Flags, &'static str); 4] = [
        (Flags::CONCENTRIC_DISCRIMINANT_CLAMPED, "concentric_discriminant_clamped"),
        (Flags::ECCENTRIC_DISCRIMINANT_CLAMPED, "eccentric_discriminant_clamped"),
        (Flags::C2_NEAR_ZERO, "c2_near_zero"),
        (Flags::ECCENTRIC_ROOT_NEGATIVE, "eccentric_root_negative"),
    ];

    /// Return the raw bits.
    pub const fn bits(self) -> u8 {
        self.0
    }

    /// Build from raw bits (unknown bits are dropped).
    pub const fn from_bits_truncate(bits: u8) -> Self {
        Flags(bits & 0x0f)
    }

    /// Return whether every flag of `other` is set.
    pub const fn contains(self, other: Flags) -> bool {
        self.0 & other.0 == other.0
    }

    /// Return whether no flag is set.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// Return the flag named `name` (as [`Flags::names`] spells it).
    pub fn from_name(name: &str) -> Option<Flags> {
        Self::NAMED.into_iter().find(|(_, n)| *n == name).map(|(f, _)| f)
    }

    /// Iterate over the names of the set flags.
    pub fn names(self) -> impl Iterator<Item = &'static str> {
        Self::NAMED.into_iter().filter(move |(f, _)| self.contains(*f)).map(|(_, n)| n)
    }
}

impl core::ops::BitOr for Flags {
    type Output = Flags;
    fn bitor(self, rhs: Flags) -> Flags {
        Flags(self.0 | rhs.0)
    }
}

impl core::ops::BitOrAssign for Flags {
    fn bitor_assign(&mut self, rhs: Flags) {
        self.0 |= rhs.0;
    }
}

impl fmt::Display for Flags {
    /// Write the set flags' names joined by `|` (nothing when empty).
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for (i, name) in self.names().enumerate() {
            if i > 0 {
                f.write_str("|")?;
            }
            f.write_str(name)?;
        }
        Ok(())
    }
}
