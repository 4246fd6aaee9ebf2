//! [`Flags`]: the numerical corner cases one MTC evaluation met (clamped discriminants of
//! Eq. 19, a vanishing `C_2` of Eq. 17, …), as a bit set with names for display, and the
//! same corner cases as masks of any number type while an evaluation runs ([`FlagMasks`]).

use crate::numeric::real::{Mask, Real};

use super::quadratic::Root;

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
    /// The CE is so far from its optimal length that it can produce almost no force:
    /// `F_isom < 10⁻⁶` (Eq. 2; `l_CE/l_CE,opt` outside about `[0.16, 3.0]` with the 2014
    /// sets). The values are the model's, but no muscle operates there (e.g. `l_CE = 10⁻³⁰⁰`
    /// gives `l̇_CE` of thousands of m/s).
    pub const CE_OUT_OF_RANGE: Flags = Flags(64);

    /// `F_isom` below which [`Flags::CE_OUT_OF_RANGE`] is set.
    pub const OUT_OF_RANGE_F_ISOM: f64 = 1e-6;

    /// Every flag with its name, in bit order.
    const NAMED: [(Flags, &'static str); 7] = [
        (Flags::CONCENTRIC_DISCRIMINANT_CLAMPED, "concentric_discriminant_clamped"),
        (Flags::ECCENTRIC_DISCRIMINANT_CLAMPED, "eccentric_discriminant_clamped"),
        (Flags::C2_NEAR_ZERO, "c2_near_zero"),
        (Flags::ECCENTRIC_ROOT_NEGATIVE, "eccentric_root_negative"),
        (Flags::NEGATIVE_FORCE, "negative_force"),
        (Flags::SEE_SLACK, "see_slack"),
        (Flags::CE_OUT_OF_RANGE, "ce_out_of_range"),
    ];

    /// Every flag's name, in bit order (bit `i` is named `NAMES[i]`).
    pub const NAMES: [&'static str; 7] = [
        "concentric_discriminant_clamped",
        "eccentric_discriminant_clamped",
        "c2_near_zero",
        "eccentric_root_negative",
        "negative_force",
        "see_slack",
        "ce_out_of_range",
    ];
}

named_bits!(Flags, 0x7f, "flag");

/// The corner cases of [`Flags`] as masks of one evaluation in progress, one per flag in
/// bit order.
#[derive(Debug, Clone, Copy)]
pub(crate) struct FlagMasks<M> {
    masks: [M; 7],
}

impl<M: Mask> FlagMasks<M> {
    /// The corner cases of the concentric root.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn concentric<R: Real<Mask = M>>(root: &Root<R>) -> Self {
        let none = root.clamped & !root.clamped;
        FlagMasks { masks: [root.clamped, none, root.c2_small, none, none, none, none] }
    }

    /// Add the corner cases of the eccentric root where `eccentric`.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn add_eccentric<R: Real<Mask = M>>(&mut self, eccentric: M, root: &Root<R>) {
        self.masks[1] = eccentric & root.clamped;
        self.masks[2] = self.masks[2] | (eccentric & root.c2_small);
        self.masks[3] = eccentric & root.value.lt(root.value.constant(0.0));
    }

    /// Add the physical corner cases: a negative force, a slack SEE, `F_isom` so small that
    /// the CE is out of its range.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn add_physical<R: Real<Mask = M>>(&mut self, negative: M, slack: M, f_isom: R) {
        self.masks[4] = negative;
        self.masks[5] = slack;
        self.masks[6] = f_isom.lt(f_isom.constant(Flags::OUT_OF_RANGE_F_ISOM));
    }

    /// The flags of lane `k` (`lanes[j]` the lanes of mask `j`, from [`Self::lanes`]).
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn lane(lanes: &[u64; 7], k: usize) -> u8 {
        let mut bits = 0;
        for (j, m) in lanes.iter().enumerate() {
            bits |= (((m >> k) & 1) as u8) << j;
        }
        bits
    }

    /// Every mask's lane bits.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn lanes(&self) -> [u64; 7] {
        let mut out = [0; 7];
        for (o, m) in out.iter_mut().zip(self.masks) {
            *o = m.lanes();
        }
        out
    }
}

impl FlagMasks<bool> {
    /// The flags of a scalar evaluation.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn scalar(&self) -> Flags {
        Flags(self.masks.iter().enumerate().fold(0, |b, (j, &m)| b | ((m as u8) << j)))
    }
}
