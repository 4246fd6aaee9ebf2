//! The exact Jacobian `∂f/∂y` of the arm's right-hand side (Eq. 20 with each muscle's
//! `l̇_CE` and activation dynamics), for implicit and stiff integrators, and the
//! sensitivities `∂f/∂u` to the two stimulations (for gradients of a run with respect to
//! the controls). The chain rule runs through each muscle's Jacobian
//! ([`Muscle::evaluate_with_jacobian`](crate::Muscle::evaluate_with_jacobian)), the
//! muscle path `l_MTC(φ)` (polynomial or site line), its lever arm `r = −dl_MTC/dφ` and the activation.

use crate::activation::{ActivationModel, FirstOrder};
use crate::contraction::jacobian::{Kinks, MtcJacobian};
use crate::error::{Allowed, HillError};

use super::motion::{ArmModel, ArmMuscle};
use super::params::state;

/// One muscle linearised at a state: its rows and how its inputs depend on the state.
struct Linear {
    /// `F_MTC` (N).
    f_mtc: f64,
    /// Lever arm `r = −dl_MTC/dφ` (m) and `dr/dφ = −d²l_MTC/dφ²` (m/rad).
    r: f64,
    dr_dphi: f64,
    /// Rows over `(l_CE, l_MTC, l̇_MTC, q)`.
    jac: MtcJacobian,
    /// `∂l_MTC/∂φ` (m/rad), `∂l̇_MTC/∂φ = (d²l_MTC/dφ²) φ̇` (m/(s·rad)), `∂l̇_MTC/∂φ̇` (m/rad).
    dl_dphi: f64,
    ddl_dphi: f64,
    /// `∂q/∂act` (1) and `∂q/∂l_CE` (1/m; Hatze only).
    dq_dact: f64,
    dq_dl: f64,
    /// `∂act'/∂act` and `∂act'/∂u` (1/s).
    rate: (f64, f64),
}

impl Linear {
    /// `∂out/∂y_j` for a row over `(l_CE, l_MTC, l̇_MTC, q)`, in state order.
    fn chain(&self, row: [f64; 4], l_idx: usize, a_idx: usize, dim: usize) -> [f64; 6] {
        let mut d = [0.0; 6];
        d[state::PHI] = row[1] * self.dl_dphi + row[2] * self.ddl_dphi;
        d[state::OMEGA] = row[2] * self.dl_dphi;
        d[l_idx] = row[0] + row[3] * self.dq_dl;
        if dim == 6 {
            d[a_idx] = row[3] * self.dq_dact;
        }
        d
    }
}

impl ArmModel {
    /// Linearise muscle `m` at state `y` (length [`ArmModel::dim`], not checked here).
    fn linear(
        &self,
        (m, l_idx, a_idx): (&ArmMuscle, usize, usize),
        y: &[f64],
    ) -> Result<Linear, HillError> {
        let (input, act, dl_dphi) = self.muscle_input((m, l_idx, a_idx), y)?;
        let l_ce = input.l_ce;
        let a = self.arm();
        let q_0 = m.muscle.params().q_0;
        let (dq_dact, dq_dl, rate) = match a.activation {
            ActivationModel::None => (1.0, 0.0, (0.0, 0.0)),
            ActivationModel::FirstOrder => {
                let f = FirstOrder { tau: a.tau_act };
                (f.activity_slope(act, q_0), 0.0, f.rate_slopes())
            }
            ActivationModel::Hatze => {
                let l_opt = m.muscle.params().l_ce_opt;
                let (dg, dl) = a.hatze.activity_slopes(act, l_ce / l_opt)?;
                (dg, dl / l_opt, a.hatze.rate_slopes())
            }
            ActivationModel::Umberger => {
                // The activity is the state clamped to [q_0, 1], as for first order.
                let clamp = FirstOrder { tau: a.tau_act }.activity_slope(act, q_0);
                (clamp, 0.0, a.umberger.rate_slopes(m.u, act))
            }
            ActivationModel::Millard => {
                let clamp = FirstOrder { tau: a.tau_act }.activity_slope(act, q_0);
                (clamp, 0.0, a.activation_dynamics().millard.rate_slopes(m.u, act))
            }
        };
        let omega = y[state::OMEGA];
        let phi = y[state::PHI];
        let d2l_dphi2 = m.path_curvature(phi, input.l_mtc, dl_dphi);
        let (out, jac) = m.muscle.evaluate_with_jacobian(self.variant(), &input)?;
        Ok(Linear {
            f_mtc: out.f_mtc,
            r: -dl_dphi,
            dr_dphi: -d2l_dphi2,
            jac,
            dl_dphi,
            ddl_dphi: d2l_dphi2 * omega,
            dq_dact,
            dq_dl,
            rate,
        })
    }

    /// Write the Jacobian `∂f/∂y` of [`ArmModel::rhs`] at `(t, y)` into `jac`, row-major
    /// (`jac[i · dim + j] = ∂f_i/∂y_j`, length `dim²`); return the kinks of both muscles.
    ///
    /// ```text
    /// ∂φ̈/∂y = Σ_m (r_m ∂F_MTC,m/∂y + F_MTC,m ∂r_m/∂y)/I,   ∂l̇_CE,m/∂y = J_m · ∂x_m/∂y
    /// x_m = (l_CE, l_MTC(φ), l_MTC'(φ) φ̇, q(act, l_CE))
    /// ```
    /// At a kink (see [`Kinks`]) the derivative is one-sided, on the side the value uses.
    ///
    /// # Errors
    /// As [`ArmModel::rhs`]; a `jac` of the wrong length (`InvalidInput` naming `jacobian length`); the Jacobian's errors
    /// ([`Muscle::evaluate_with_jacobian`](crate::Muscle::evaluate_with_jacobian)).
    pub fn jacobian(&self, _t: f64, y: &[f64], jac: &mut [f64]) -> Result<Kinks, HillError> {
        let dim = self.dim();
        self.check_len(y.len())?;
        let n = (dim * dim) as f64;
        HillError::check_input("jacobian length", jac.len() as f64, Allowed::Closed(n, n))?;
        jac.fill(0.0);
        jac[state::PHI * dim + state::OMEGA] = 1.0;
        let inertia = self.arm().inertia;
        let mut kinks = Kinks::NONE;
        for muscle @ (_, l_idx, a_idx) in self.muscles() {
            let lin = self.linear(muscle, y)?;
            kinks |= lin.jac.kinks;
            let d_f = lin.chain(lin.jac.d_f_mtc, l_idx, a_idx, dim);
            let d_v = lin.chain(lin.jac.d_dot_l_ce, l_idx, a_idx, dim);
            for j in 0..dim {
                let torque =
                    lin.r * d_f[j] + if j == state::PHI { lin.f_mtc * lin.dr_dphi } else { 0.0 };
                jac[state::OMEGA * dim + j] += torque / inertia;
                jac[l_idx * dim + j] = d_v[j];
            }
            if dim == 6 {
                jac[a_idx * dim + a_idx] = lin.rate.0;
            }
        }
        Ok(kinks)
    }

    /// Write `∂f/∂u` of [`ArmModel::rhs`] at `(t, y)` into `out`, row-major `dim × 2`
    /// (`out[i · 2 + k]`, `k = 0` flexor, `1` extensor stimulation `u` = `q_flex`, `q_ext`).
    ///
    /// Without activation dynamics `u` is the activity `q` itself (entering through each
    /// muscle's `∂/∂q`); with them it drives the activation state (`1/τ` or Hatze's `m`).
    ///
    /// # Errors
    /// As [`ArmModel::jacobian`]; an `out` of the wrong length.
    pub fn stimulation_jacobian(
        &self,
        _t: f64,
        y: &[f64],
        out: &mut [f64],
    ) -> Result<(), HillError> {
        let dim = self.dim();
        self.check_len(y.len())?;
        let n = (2 * dim) as f64;
        HillError::check_input(
            "stimulation jacobian length",
            out.len() as f64,
            Allowed::Closed(n, n),
        )?;
        out.fill(0.0);
        let inertia = self.arm().inertia;
        for (k, muscle @ (_, l_idx, a_idx)) in self.muscles().into_iter().enumerate() {
            let lin = self.linear(muscle, y)?;
            if dim == 6 {
                out[a_idx * 2 + k] = lin.rate.1;
            } else {
                out[state::OMEGA * 2 + k] = lin.r * lin.jac.d_f_mtc[3] / inertia;
                out[l_idx * 2 + k] = lin.jac.d_dot_l_ce[3];
            }
        }
        Ok(())
    }
}
