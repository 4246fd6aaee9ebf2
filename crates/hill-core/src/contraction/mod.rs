//! Contraction dynamics (paper section 2.5; model.md "Evaluation order"): the force
//! balance of Eq. 1 at the MTC, `F_CE(l̇_CE) + F_PEE = F_SEE + F_SDE(l̇_CE)`, is a
//! quadratic in the CE velocity (Eq. 16–18) whose root (Eq. 19) gives `l̇_CE` on the
//! concentric (Eq. 3) or eccentric (Eq. 8) hyperbola. This module holds the types of one
//! evaluation — [`ModelVariant`], [`MtcInput`], [`MtcOutput`], [`Branch`], [`Flags`] —;
//! `evaluation` is [`Muscle::evaluate`](crate::Muscle::evaluate) itself, `quadratic`
//! the coefficients and the cancellation-free root, `flags` the corner-case bit set;
//! `jacobian` the exact derivatives of one evaluation and `residual` the implicit form.

mod evaluation;
mod flags;
pub mod jacobian;
mod quadratic;
pub mod residual;

pub use flags::Flags;
pub(crate) use flags::named_bits;
pub(crate) use quadratic::C2_RELATIVE_FLOOR;

/// Which model to evaluate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum ModelVariant {
    /// Haeufle et al. (2014): concentric and eccentric force–velocity hyperbolas.
    #[default]
    Haeufle2014,
    /// Günther et al. (2007) / Mörl et al. (2012): the concentric hyperbola for every velocity.
    Previous,
}

impl ModelVariant {
    /// Both variants, 2014 model first.
    pub const ALL: [ModelVariant; 2] = [ModelVariant::Haeufle2014, ModelVariant::Previous];

    /// Return the lower-case name used by files and front ends (`haeufle2014`, `previous`).
    pub const fn name(self) -> &'static str {
        match self {
            ModelVariant::Haeufle2014 => "haeufle2014",
            ModelVariant::Previous => "previous",
        }
    }

    /// Parse a name as returned by [`Self::name`].
    pub fn from_name(name: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|v| v.name() == name)
    }
}

/// The force–velocity hyperbola a result lies on.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Branch {
    /// Eq. 3 (`l̇_CE ≤ 0`, and every velocity in [`ModelVariant::Previous`]).
    Concentric,
    /// Eq. 8 (`l̇_CE > 0` in [`ModelVariant::Haeufle2014`]).
    Eccentric,
}

impl Branch {
    /// Return the lower-case name (`concentric`, `eccentric`).
    pub const fn name(self) -> &'static str {
        match self {
            Branch::Concentric => "concentric",
            Branch::Eccentric => "eccentric",
        }
    }
}

/// The inputs of one MTC evaluation.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MtcInput {
    /// CE length `l_CE` (m), the state variable.
    #[cfg_attr(feature = "serde", serde(rename = "l_CE"))]
    pub l_ce: f64,
    /// MTC length `l_MTC` (m).
    #[cfg_attr(feature = "serde", serde(rename = "l_MTC"))]
    pub l_mtc: f64,
    /// MTC velocity `l̇_MTC` (m/s, positive = lengthening).
    #[cfg_attr(feature = "serde", serde(rename = "dot_l_MTC"))]
    pub dot_l_mtc: f64,
    /// Activity `q` (1), in `[q_0, 1]`.
    pub q: f64,
}

/// Everything one MTC evaluation computes.
///
/// With the `serde` feature it serializes with the CLI's column names (`F_MTC`,
/// `dot_l_CE`, …, `branch`, `flags` as a list of names), in the order of `hill eval`.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(deny_unknown_fields))]
pub struct MtcOutput {
    /// CE velocity `l̇_CE` (m/s), Eq. 19.
    #[cfg_attr(feature = "serde", serde(rename = "dot_l_CE"))]
    pub dot_l_ce: f64,
    /// MTC force `F_MTC = F_SEE + F_SDE` (N).
    #[cfg_attr(feature = "serde", serde(rename = "F_MTC"))]
    pub f_mtc: f64,
    /// SEE force (N), Eq. 14.
    #[cfg_attr(feature = "serde", serde(rename = "F_SEE"))]
    pub f_see: f64,
    /// PEE force (N), Eq. 12.
    #[cfg_attr(feature = "serde", serde(rename = "F_PEE"))]
    pub f_pee: f64,
    /// Normalised isometric force (1), Eq. 2.
    #[cfg_attr(feature = "serde", serde(rename = "F_isom"))]
    pub f_isom: f64,
    /// CE force (N), Eq. 3 / 8.
    #[cfg_attr(feature = "serde", serde(rename = "F_CE"))]
    pub f_ce: f64,
    /// SDE force (N), Eq. 13.
    #[cfg_attr(feature = "serde", serde(rename = "F_SDE"))]
    pub f_sde: f64,
    /// The force–velocity branch taken.
    pub branch: Branch,
    /// Numerical corner cases met.
    pub flags: Flags,
}
