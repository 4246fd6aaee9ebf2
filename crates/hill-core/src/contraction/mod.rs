//! Contraction dynamics (paper section 2.5; docs/reference/model.md#evaluation-order): the force
//! balance of Eq. 1 at the MTC, `F_CE(l̇_CE) + F_PEE = F_SEE + F_SDE(l̇_CE)`, is a
//! quadratic in the CE velocity (Eq. 16–18) whose root (Eq. 19) gives `l̇_CE` on the
//! concentric (Eq. 3) or eccentric (Eq. 8) hyperbola. This module holds the types of one
//! evaluation — [`ModelVariant`], [`MtcInput`], [`MtcOutput`], [`Branch`], [`Flags`] —;
//! `evaluation` is the evaluation itself, generic over the number type, with
//! [`Muscle::evaluate`](crate::Muscle::evaluate) on top; `quadratic` the coefficients and the
//! cancellation-free root; `flags` the corner-case bit set; `outputs` the table of outputs
//! every output list is generated from; `jacobian` the exact derivatives of one evaluation
//! (the same equations on dual numbers) and `residual` the implicit form.

pub(crate) mod evaluation;
mod flags;
pub mod jacobian;
mod outputs;
mod quadratic;
pub mod residual;

pub(crate) use flags::FlagMasks;
pub use flags::Flags;
#[cfg(feature = "alloc")]
pub(crate) use flags::named_bits;
pub use outputs::MtcOutput;
pub(crate) use outputs::real_outputs;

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
