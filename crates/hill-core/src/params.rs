//! Muscle parameters (docs/reference/model.md#muscle-parameters) and the
//! validated [`Muscle`] with its derived constants.

use crate::constants::Consts;
use crate::error::{Allowed, HillError};

/// Primary parameters of one muscle–tendon complex (SI units).
///
/// Field names follow the paper's symbols; [`MuscleParams::NAMES`] lists the code names of
/// docs/reference/model.md#muscle-parameters (`F_max`, `l_CEopt`, …) used by files and front ends.
/// Build a [`Muscle`] with [`MuscleParams::validate`] before evaluating.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleParams {
    /// `F_max` (N): maximum isometric force (Eq. 3).
    pub f_max: f64,
    /// `l_CE,opt` (m): optimal CE length (Eq. 2).
    pub l_ce_opt: f64,
    /// `ΔW_des` (1): width of the descending limb of the force–length relation (Eq. 2).
    pub delta_w_des: f64,
    /// `ΔW_asc` (1): width of the ascending limb (Eq. 2).
    pub delta_w_asc: f64,
    /// `ν_CE,des` (1): exponent of the descending limb (Eq. 2).
    pub nu_ce_des: f64,
    /// `ν_CE,asc` (1): exponent of the ascending limb (Eq. 2).
    pub nu_ce_asc: f64,
    /// `A_rel,0` (1): normalised Hill parameter A (Eq. 4–6).
    pub a_rel0: f64,
    /// `B_rel,0` (1/s): normalised Hill parameter B (Eq. 5, 7).
    pub b_rel0: f64,
    /// `S_e` (1): eccentric/concentric slope ratio at `l̇_CE = 0` (Eq. 9).
    pub s_e: f64,
    /// `F_e` (1): eccentric force asymptote relative to `q F_isom F_max` (Eq. 10).
    pub f_e: f64,
    /// `𝓛_PEE,0` (1): PEE rest length relative to `l_CE,opt` (Eq. 12).
    pub l_pee0_rel: f64,
    /// `ν_PEE` (1): PEE exponent (Eq. 12).
    pub nu_pee: f64,
    /// `𝓕_PEE` (1): PEE force at `l_CE = (1 + ΔW_des) l_CE,opt` relative to `F_max` (Eq. 12).
    pub f_pee: f64,
    /// `l_SEE,0` (m): SEE rest length (Eq. 14).
    pub l_see0: f64,
    /// `ΔU_SEE,nll` (1): relative SEE stretch at the non-linear/linear transition (Eq. 14).
    pub delta_u_see_nll: f64,
    /// `ΔU_SEE,l` (1): relative additional stretch of the linear part per `ΔF_SEE,0` (Eq. 14).
    pub delta_u_see_l: f64,
    /// `ΔF_SEE,0` (N): SEE force at the transition (Eq. 14).
    pub delta_f_see0: f64,
    /// `D_SE` (1): SDE damping factor, `d_SE,max = D_SE F_max A_rel,0 / (l_CE,opt B_rel,0)` (Eq. 13).
    pub d_se: f64,
    /// `R_SE` (1): SDE damping at zero force relative to `d_SE,max` (Eq. 13).
    pub r_se: f64,
    /// `q_0` (1): lowest admissible activity (paper, section 2).
    pub q_0: f64,
}

impl MuscleParams {
    /// Code names (docs/reference/model.md#muscle-parameters) of every field, in declaration order;
    /// `q_0` is the activity floor.
    ///
    /// The exponents carry the paper's symbol ν: `nu_CElimb_des`, `nu_CElimb_asc`, `nu_PEE`.
    pub const NAMES: [&'static str; 20] = [
        "F_max",
        "l_CEopt",
        "DeltaW_limb_des",
        "DeltaW_limb_asc",
        "nu_CElimb_des",
        "nu_CElimb_asc",
        "A_rel0",
        "B_rel0",
        "S_eccentric",
        "F_eccentric",
        "L_PEE0",
        "nu_PEE",
        "F_PEE",
        "l_SEE0",
        "DeltaU_SEEnll",
        "DeltaU_SEEl",
        "DeltaF_SEE0",
        "D_SE",
        "R_SE",
        "q_0",
    ];

    /// Deprecated spellings of code names, as `(old, new)`: the exponents were once named
    /// with a `v` for ν. [`Self::get_mut`] and [`Self::get`] still accept the old names.
    pub const DEPRECATED_NAMES: [(&'static str, &'static str); 3] =
        [("v_CElimb_des", "nu_CElimb_des"), ("v_CElimb_asc", "nu_CElimb_asc"), ("v_PEE", "nu_PEE")];

    /// Return the elbow flexor set of the 2014 publication.
    pub const fn flexor_2014() -> Self {
        Self::elbow(1420.0, 0.092, 0.172, 568.0)
    }

    /// Return the Kistemaker et al. (2006) elbow extensor set
    /// (docs/reference/model.md#muscle-parameters).
    pub const fn extensor_2014() -> Self {
        Self::elbow(1550.0, 0.093, 0.187, 620.0)
    }

    const fn elbow(f_max: f64, l_ce_opt: f64, l_see0: f64, delta_f_see0: f64) -> Self {
        MuscleParams {
            f_max,
            l_ce_opt,
            delta_w_des: 0.35,
            delta_w_asc: 0.35,
            nu_ce_des: 1.5,
            nu_ce_asc: 3.0,
            a_rel0: 0.25,
            b_rel0: 2.25,
            s_e: 2.0,
            f_e: 1.5,
            l_pee0_rel: 0.9,
            nu_pee: 2.5,
            f_pee: 2.0,
            l_see0,
            delta_u_see_nll: 0.0425,
            delta_u_see_l: 0.017,
            delta_f_see0,
            d_se: 0.3,
            r_se: 0.01,
            q_0: 0.001,
        }
    }

    /// Return a mutable reference to the field with code name `name`, if there is one
    /// (a deprecated name of [`Self::DEPRECATED_NAMES`] names the same field).
    pub fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(match name {
            "F_max" => &mut self.f_max,
            "l_CEopt" => &mut self.l_ce_opt,
            "DeltaW_limb_des" => &mut self.delta_w_des,
            "DeltaW_limb_asc" => &mut self.delta_w_asc,
            "nu_CElimb_des" | "v_CElimb_des" => &mut self.nu_ce_des,
            "nu_CElimb_asc" | "v_CElimb_asc" => &mut self.nu_ce_asc,
            "A_rel0" => &mut self.a_rel0,
            "B_rel0" => &mut self.b_rel0,
            "S_eccentric" => &mut self.s_e,
            "F_eccentric" => &mut self.f_e,
            "L_PEE0" => &mut self.l_pee0_rel,
            "nu_PEE" | "v_PEE" => &mut self.nu_pee,
            "F_PEE" => &mut self.f_pee,
            "l_SEE0" => &mut self.l_see0,
            "DeltaU_SEEnll" => &mut self.delta_u_see_nll,
            "DeltaU_SEEl" => &mut self.delta_u_see_l,
            "DeltaF_SEE0" => &mut self.delta_f_see0,
            "D_SE" => &mut self.d_se,
            "R_SE" => &mut self.r_se,
            "q_0" => &mut self.q_0,
            _ => return None,
        })
    }

    /// Return the value of the field with code name `name`, if there is one.
    pub fn get(&self, name: &str) -> Option<f64> {
        let mut copy = *self;
        copy.get_mut(name).map(|v| *v)
    }

    /// Check every parameter and precompute the derived constants.
    ///
    /// # Errors
    /// [`HillError::InvalidParameter`] for the first parameter (in [`Self::NAMES`]
    /// order) that is non-finite or physically impossible.
    ///
    /// # Examples
    /// ```
    /// use hill_core::MuscleParams;
    /// let muscle = MuscleParams::flexor_2014().validate()?;
    /// assert!((muscle.d_se_max() - 514.49).abs() < 0.01);
    /// let bad = MuscleParams { f_max: -1.0, ..MuscleParams::flexor_2014() };
    /// assert_eq!(bad.validate().unwrap_err().to_string(),
    ///            "invalid parameter F_max = -1: must be finite and > 0");
    /// # Ok::<(), hill_core::HillError>(())
    /// ```
    pub fn validate(&self) -> Result<Muscle, HillError> {
        use Allowed::{Above, Closed};
        let check = HillError::check_parameter;
        check("F_max", self.f_max, Above(0.0))?;
        check("l_CEopt", self.l_ce_opt, Above(0.0))?;
        check("DeltaW_limb_des", self.delta_w_des, Above(0.0))?;
        check("DeltaW_limb_asc", self.delta_w_asc, Above(0.0))?;
        check("nu_CElimb_des", self.nu_ce_des, Above(0.0))?;
        check("nu_CElimb_asc", self.nu_ce_asc, Above(0.0))?;
        check("A_rel0", self.a_rel0, Above(0.0))?;
        check("B_rel0", self.b_rel0, Above(0.0))?;
        check("S_eccentric", self.s_e, Above(0.0))?;
        check("F_eccentric", self.f_e, Above(1.0))?;
        check("L_PEE0", self.l_pee0_rel, Above(0.0))?;
        check("L_PEE0", self.l_pee0_rel, Allowed::Below(1.0 + self.delta_w_des))?;
        check("nu_PEE", self.nu_pee, Above(0.0))?;
        check("F_PEE", self.f_pee, Allowed::AtLeast(0.0))?;
        check("l_SEE0", self.l_see0, Above(0.0))?;
        check("DeltaU_SEEnll", self.delta_u_see_nll, Above(0.0))?;
        check("DeltaU_SEEl", self.delta_u_see_l, Above(0.0))?;
        check("DeltaF_SEE0", self.delta_f_see0, Above(0.0))?;
        check("D_SE", self.d_se, Above(0.0))?;
        check("R_SE", self.r_se, Closed(0.0, 1.0))?;
        check("q_0", self.q_0, Closed(f64::MIN_POSITIVE, 1.0))?;
        Ok(Muscle::derive(*self))
    }
}

/// A validated muscle: primary parameters plus the derived constants of
/// docs/reference/model.md#derived-constants.
///
/// Built only by [`MuscleParams::validate`], so every evaluation can rely on
/// physically meaningful parameters.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Muscle {
    p: MuscleParams,
    c: Consts<f64>,
    nu_see: f64,
}

impl Muscle {
    fn derive(p: MuscleParams) -> Self {
        Muscle { c: Consts::derive(&p), nu_see: p.delta_u_see_nll / p.delta_u_see_l, p }
    }

    /// Return the primary parameters.
    pub fn params(&self) -> &MuscleParams {
        &self.p
    }

    /// The constants the model's equations read.
    #[cfg_attr(not(debug_assertions), inline(always))]
    pub(crate) fn consts(&self) -> &Consts<f64> {
        &self.c
    }

    /// `l_PEE,0 = 𝓛_PEE,0 · l_CE,opt` (m), Eq. 12.
    pub fn l_pee0(&self) -> f64 {
        self.c.l_pee0
    }

    /// `K_PEE = 𝓕_PEE F_max / (l_CE,opt (ΔW_des + 1 − 𝓛_PEE,0))^ν_PEE` (N/m^ν_PEE), Eq. 12.
    pub fn k_pee(&self) -> f64 {
        self.c.k_pee
    }

    /// `d_SE,max = D_SE F_max A_rel,0 / (l_CE,opt B_rel,0)` (N·s/m), Eq. 13 as coded.
    pub fn d_se_max(&self) -> f64 {
        self.c.d_se_max
    }

    /// `l_SEE,nll = (1 + ΔU_SEE,nll) l_SEE,0` (m), Eq. 14.
    pub fn l_see_nll(&self) -> f64 {
        self.c.l_see_nll
    }

    /// `ν_SEE = ΔU_SEE,nll / ΔU_SEE,l` (1), Eq. 14.
    pub fn nu_see(&self) -> f64 {
        self.nu_see
    }

    /// `K_SEE,nl = ΔF_SEE,0 / (ΔU_SEE,nll l_SEE,0)^ν_SEE` (N/m^ν_SEE), Eq. 14.
    pub fn k_see_nl(&self) -> f64 {
        self.c.k_see_nl
    }

    /// `K_SEE,l = ΔF_SEE,0 / (ΔU_SEE,l l_SEE,0)` (N/m), Eq. 14.
    pub fn k_see_l(&self) -> f64 {
        self.c.k_see_l
    }

    /// `1/l_CE,opt` (1/m).
    pub(crate) fn inv_l_ce_opt(&self) -> f64 {
        self.c.inv_l_ce_opt
    }
}

impl TryFrom<MuscleParams> for Muscle {
    type Error = HillError;
    fn try_from(p: MuscleParams) -> Result<Self, HillError> {
        p.validate()
    }
}
