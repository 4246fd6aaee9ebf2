//! [`Flags`]: the numerical corner cases one MTC evaluation met (clamped discriminants of
//! Eq. 19, a vanishing `C_2` of Eq. 17, …), as a bit set with names for display.

/// Implement the bit-set methods (`bits`, `from_bits_truncate`, `contains`, `is_empty`,
/// `from_name`, `names`), `|`, `|=` and `Display` (names joined by `|`) for a `struct T(u8)` with a
/// `NAMED: [(T, &str); _]` table; `$mask` keeps the known bits. Shared by [`Flags`] and
/// [`Kinks`](super::jacobian::Kinks).
macro_rules! named_bits {
    ($t:ident, $mask:expr, $what:literal) => {
        impl $t {
            /// Return the raw bits.
            pub const fn bits(self) -> u8 {
                self.0
            }

            /// Build from raw bits (unknown bits are dropped).
            pub const fn from_bits_truncate(bits: u8) -> Self {
                $t(bits & $mask)
            }

            #[doc = concat!("Return whether every ", $what, " of `other` is set.")]
            pub const fn contains(self, other: $t) -> bool {
                self.0 & other.0 == other.0
            }

            #[doc = concat!("Return whether no ", $what, " is set.")]
            pub const fn is_empty(self) -> bool {
                self.0 == 0
            }

            #[doc = concat!("Return the ", $what, " named `name` (as `names` spells it).")]
            pub fn from_name(name: &str) -> Option<$t> {
                Self::NAMED.into_iter().find(|(_, n)| *n == name).map(|(f, _)| f)
            }

            #[doc = concat!("Iterate over the names of the set ", $what, "s.")]
            pub fn names(self) -> impl Iterator<Item = &'static str> {
                Self::NAMED.into_iter().filter(move |(f, _)| self.contains(*f)).map(|(_, n)| n)
            }
        }

        impl core::ops::BitOr for $t {
            type Output = $t;
            fn bitor(self, rhs: $t) -> $t {
                $t(self.0 | rhs.0)
            }
        }

        impl core::ops::BitOrAssign for $t {
            fn bitor_assign(&mut self, rhs: $t) {
                self.0 |= rhs.0;
            }
        }

        impl core::fmt::Display for $t {
            /// Write the set names joined by `|` (nothing when empty).
            fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
                for (i, name) in self.names().enumerate() {
                    if i > 0 {
                        f.write_str("|")?;
                    }
                    f.write_str(name)?;
                }
                Ok(())
            }
        }
    };
}
pub(crate) use named_bits;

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
    /// A non-physical pulling force came out negative: `F_CE < 0` or `F_MTC < 0`. The
    /// values are the authors' (kept: the golden data has them). It happens where the
    /// contraction is fast against a weak or slack tendon, e.g. a slack SEE (`F_SEE = 0`)
    /// with the CE shortening faster than its Hill curve allows at that force
    /// (`l_CE = 0.09, l_MTC = 0.2, l̇_MTC = 0.1, q = 0.5` for the flexor gives
    /// `F_CE ≈ −31 N`), or a fast-shortening MTC whose damping `F_SDE` outweighs `F_SEE`.
    pub const NEGATIVE_FORCE: Flags = Flags(16);
    /// The SEE is slack: `l_SEE = |l_MTC − l_CE| ≤ l_SEE,0`, so `F_SEE = 0` (Eq. 14) and
    /// the MTC transmits only the damping force `F_SDE`.
    pub const SEE_SLACK: Flags = Flags(32);

    /// Every flag with its name, in bit order.
    const NAMED: [(Flags, &'static str); 6] = [
        (Flags::CONCENTRIC_DISCRIMINANT_CLAMPED, "concentric_discriminant_clamped"),
        (Flags::ECCENTRIC_DISCRIMINANT_CLAMPED, "eccentric_discriminant_clamped"),
        (Flags::C2_NEAR_ZERO, "c2_near_zero"),
        (Flags::ECCENTRIC_ROOT_NEGATIVE, "eccentric_root_negative"),
        (Flags::NEGATIVE_FORCE, "negative_force"),
        (Flags::SEE_SLACK, "see_slack"),
    ];

    /// Every flag's name, in bit order (bit `i` is named `NAMES[i]`).
    pub const NAMES: [&'static str; 6] = [
        "concentric_discriminant_clamped",
        "eccentric_discriminant_clamped",
        "c2_near_zero",
        "eccentric_root_negative",
        "negative_force",
        "see_slack",
    ];
}

named_bits!(Flags, 0x3f, "flag");
