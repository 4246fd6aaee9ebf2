//! The muscles of one `hill.muscle` instance, advanced over MuJoCo's steps by hill-core's
//! [`MuscleBank`].
//!
//! MuJoCo owns the state: each actuator's `act` entries hold `l_CE` (m) and, with
//! activation dynamics, the activation state. Before every step (and every Runge–Kutta
//! stage) the plugin copies the actuators' lengths, velocities, controls and `act` entries
//! into the [`Columns`], calls [`Instance::step`], and copies back
//!
//! * the rates `act_dot = (y(t + dt) − y(t))/dt`, so that MuJoCo's own update of `act`
//!   (`act + dt · act_dot`) lands on the state the bank computed over `dt` along the
//!   linear MTC path from the current length and velocity;
//! * `F_MTC` at the start of the step, applied as actuator force `−F_MTC` over the step;
//! * the starting `l_CE`: an `l_CE` of exactly 0 (what `mj_resetData` leaves) means "not
//!   started" and is replaced by the static equilibrium (paper section 2.6) for the
//!   current length and activity, written back into `act`.

use hill_core::bank::{BankError, Kinematics, MuscleBank, Path, Report, State};
use hill_core::{ActivationDynamics, ActivationModel, HillError, Muscle};

use crate::config::{Config, ConfigError};

/// A bit of the `limits` column beside hill-core's [`Limits`](hill_core::bank::Limits): the control was outside
/// the muscle's drive range (`[q_0, 1]` without activation dynamics, `[0, 1]` with them)
/// and was clamped into it, as MuJoCo's own muscle clamps its control.
pub const CTRL_CLAMPED: u8 = 16;

/// One actuator of an instance as MuJoCo describes it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Actuator<'a> {
    /// The actuator id.
    pub id: i32,
    /// Its `actdim` (MuJoCo's `actuator_actnum`).
    pub actdim: i32,
    /// Its `user` data (`nuser_actuator` numbers).
    pub user: &'a [f64],
}

/// Building an instance failed for the actuator at `index` (in instance order), or for
/// the instance as a whole (`index` is `None`).
#[derive(Debug, Clone, PartialEq)]
pub struct SetupError {
    /// The actuator's position in the instance, if the error is its own.
    pub index: Option<usize>,
    /// What is wrong.
    pub error: ConfigError,
}

/// The per-muscle columns an instance exchanges with MuJoCo, one entry per actuator in
/// instance order (`n` entries each, allocated once).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Columns {
    /// In: actuator ids.
    pub actuator: Vec<i32>,
    /// In: `actuator_length` (m).
    pub length: Vec<f64>,
    /// In: `actuator_velocity` (m/s).
    pub velocity: Vec<f64>,
    /// In: the control (after MuJoCo's `ctrlrange` clamp): the activity `q` without
    /// activation dynamics, the stimulation `u` with them.
    pub ctrl: Vec<f64>,
    /// In: `l_CE` (m) from `act`; out: the step's starting `l_CE` (the equilibrium if it
    /// was 0).
    pub l_ce: Vec<f64>,
    /// In: the activation state from `act` (ignored without activation dynamics).
    pub act: Vec<f64>,
    /// Out: `(l_CE(t + dt) − l_CE(t))/dt` (m/s).
    pub dot_l_ce: Vec<f64>,
    /// Out: `(act(t + dt) − act(t))/dt` (1/s).
    pub dot_act: Vec<f64>,
    /// Out: `F_MTC` (N) at the start of the step.
    pub f_mtc: Vec<f64>,
    /// Out: the activity `q` at the start of the step.
    pub q: Vec<f64>,
    /// Out: the model flags of the step's evaluations (hill-core's `Flags` bits).
    pub flags: Vec<u8>,
    /// Out: the safeguards that acted (hill-core's [`Limits`](hill_core::bank::Limits) bits
    /// and [`CTRL_CLAMPED`]).
    pub limits: Vec<u8>,
}

impl Columns {
    fn zeroed(actuator: Vec<i32>) -> Self {
        let n = actuator.len();
        let f = || vec![0.0; n];
        Columns {
            actuator,
            length: f(),
            velocity: f(),
            ctrl: f(),
            l_ce: f(),
            act: f(),
            dot_l_ce: f(),
            dot_act: f(),
            f_mtc: f(),
            q: f(),
            flags: vec![0; n],
            limits: vec![0; n],
        }
    }

    /// Zero every column but the actuator ids.
    fn clear(&mut self) {
        let actuator = core::mem::take(&mut self.actuator);
        *self = Columns::zeroed(actuator);
    }
}

/// Work columns of [`Instance::step`], allocated once.
#[derive(Debug, Clone, PartialEq, Default)]
struct Scratch {
    l_mtc: Vec<f64>,
    drive: Vec<f64>,
    l_ce_end: Vec<f64>,
    act_end: Vec<f64>,
    equilibrium: Vec<f64>,
    equilibrium_limits: Vec<u8>,
    extra_limits: Vec<u8>,
}

/// The muscles of one instance (see the module docs).
#[derive(Debug, Clone, PartialEq)]
pub struct Instance {
    bank: MuscleBank,
    offset: Vec<f64>,
    /// The lowest drive each muscle accepts (`q_0` without activation dynamics, else 0).
    drive_floor: Vec<f64>,
    /// The columns exchanged with MuJoCo.
    pub columns: Columns,
    scratch: Scratch,
}

impl Instance {
    /// Build the instance of `config` for `actuators`.
    ///
    /// # Errors
    /// [`SetupError`] naming the first actuator (or the instance) whose configuration is
    /// unusable.
    pub fn new(config: &Config, actuators: &[Actuator<'_>]) -> Result<Self, SetupError> {
        if let Some(first) = actuators.first() {
            let error = |error| SetupError { index: None, error };
            config.check_user_size(first.user.len()).map_err(error)?;
        }
        let mut muscles: Vec<Muscle> = Vec::with_capacity(actuators.len());
        let mut activation: Vec<ActivationDynamics> = Vec::with_capacity(actuators.len());
        let mut offset = Vec::with_capacity(actuators.len());
        for (index, a) in actuators.iter().enumerate() {
            let setup = config
                .muscle(a.actdim, a.user)
                .map_err(|error| SetupError { index: Some(index), error })?;
            let muscle = setup.params.validate().expect("Config::muscle validated the parameters");
            muscles.push(muscle);
            activation.push(setup.activation);
            offset.push(setup.offset);
        }
        let bank = MuscleBank::new(config.variant, &muscles, &activation)
            .expect("Config::muscle validated the activation dynamics")
            .with_substeps(config.substeps)
            .expect("Config::parse checked substeps");
        let drive_floor = muscles
            .iter()
            .map(|m| if config.activation == ActivationModel::None { m.params().q_0 } else { 0.0 })
            .collect();
        let n = actuators.len();
        let scratch = Scratch {
            l_mtc: vec![0.0; n],
            drive: vec![0.0; n],
            l_ce_end: vec![0.0; n],
            act_end: vec![0.0; n],
            equilibrium: vec![0.0; n],
            equilibrium_limits: vec![0; n],
            extra_limits: vec![0; n],
        };
        let columns = Columns::zeroed(actuators.iter().map(|a| a.id).collect());
        Ok(Instance { bank, offset, drive_floor, columns, scratch })
    }

    /// Return the number of muscles.
    pub fn len(&self) -> usize {
        self.bank.len()
    }

    /// Return whether the instance has no muscle.
    pub fn is_empty(&self) -> bool {
        self.bank.is_empty()
    }

    /// Zero every column (a reset `mjData`).
    pub fn reset(&mut self) {
        self.columns.clear();
    }

    /// Copy the columns of `other`, an instance of the same model (a copied `mjData`).
    pub fn copy_columns_from(&mut self, other: &Instance) {
        self.columns.clone_from(&other.columns);
    }

    /// Advance every muscle over one engine step of `dt` seconds from the inputs in
    /// [`Instance::columns`], writing its outputs (see the module docs).
    ///
    /// # Errors
    /// [`BankError`] naming the first muscle with an invalid input (a non-finite control,
    /// a non-positive MTC length, a state outside the model's domain, `dt ≤ 0`).
    pub fn step(&mut self, dt: f64) -> Result<(), BankError> {
        let (c, s) = (&mut self.columns, &mut self.scratch);
        for i in 0..c.l_ce.len() {
            s.l_mtc[i] = self.offset[i] + c.length[i];
            let (u, lo) = (c.ctrl[i], self.drive_floor[i]);
            s.drive[i] = u.clamp(lo, 1.0);
            s.extra_limits[i] = if u < lo || u > 1.0 { CTRL_CLAMPED } else { 0 };
        }
        let start = Kinematics { l_mtc: &s.l_mtc, dot_l_mtc: &c.velocity };
        if c.l_ce.contains(&0.0) {
            let state = State { l_ce: &mut s.equilibrium, act: &mut c.act };
            self.bank.equilibrium(&start, &s.drive, state, Some(&mut s.equilibrium_limits))?;
            for i in 0..c.l_ce.len() {
                if c.l_ce[i] == 0.0 {
                    c.l_ce[i] = s.equilibrium[i];
                    s.extra_limits[i] |= s.equilibrium_limits[i];
                }
            }
        }
        s.l_ce_end.copy_from_slice(&c.l_ce);
        s.act_end.copy_from_slice(&c.act);
        let report = Report {
            f_mtc: Some(&mut c.f_mtc),
            flags: Some(&mut c.flags),
            limits: Some(&mut c.limits),
        };
        let state = State { l_ce: &mut s.l_ce_end, act: &mut s.act_end };
        self.bank.step(dt, &Path::Linear { start }, &s.drive, state, report)?;
        for i in 0..c.l_ce.len() {
            c.dot_l_ce[i] = (s.l_ce_end[i] - c.l_ce[i]) / dt;
            c.dot_act[i] = (s.act_end[i] - c.act[i]) / dt;
            c.limits[i] |= s.extra_limits[i];
            let (m, a) = self.bank.muscle(i);
            c.q[i] = a
                .activity(s.drive[i], c.act[i], c.l_ce[i], m.params().q_0, m.params().l_ce_opt)
                .map_err(|error: HillError| BankError { index: i, error })?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use approx::assert_relative_eq;
    use hill_core::bank::Limits;
    use hill_core::{ModelVariant, MuscleParams};

    use super::*;
    use crate::config::ATTRIBUTES;

    fn config(pairs: &[(&str, &str)]) -> Config {
        let values: Vec<_> = ATTRIBUTES
            .iter()
            .map(|a| pairs.iter().find(|(k, _)| k == a).map(|(_, v)| *v))
            .collect();
        Config::parse(&values).unwrap()
    }

    fn flexor_and_extensor(pairs: &[(&str, &str)], actdim: i32) -> Instance {
        let mut pairs = pairs.to_vec();
        pairs.push(("per_actuator", "F_max l_CEopt l_SEE0 DeltaF_SEE0"));
        let rows = [[1420.0, 0.092, 0.172, 568.0], [1550.0, 0.093, 0.187, 620.0]];
        let actuators = [
            Actuator { id: 3, actdim, user: &rows[0] },
            Actuator { id: 5, actdim, user: &rows[1] },
        ];
        Instance::new(&config(&pairs), &actuators).unwrap()
    }

    #[test]
    fn a_first_step_starts_from_the_static_equilibrium() {
        let mut inst = flexor_and_extensor(&[], 1);
        let c = &mut inst.columns;
        assert_eq!(c.actuator, [3, 5]);
        c.length.copy_from_slice(&[0.26, 0.25]);
        c.ctrl.copy_from_slice(&[0.66, 0.12]);
        inst.step(1e-3).unwrap();
        let c = &inst.columns;
        let expected = [
            MuscleParams::flexor_2014().validate().unwrap().equilibrium_l_ce(0.26, 0.66).unwrap(),
            MuscleParams::extensor_2014().validate().unwrap().equilibrium_l_ce(0.25, 0.12).unwrap(),
        ];
        assert_relative_eq!(c.l_ce[0], expected[0], max_relative = 1e-14);
        assert_relative_eq!(c.l_ce[1], expected[1], max_relative = 1e-14);
        // Held at its equilibrium length, a muscle stays there: no CE motion, and its
        // tension is the SEE force there (Eq. 14).
        assert!(c.dot_l_ce.iter().all(|v| v.abs() < 1e-9), "{:?}", c.dot_l_ce);
        let m = MuscleParams::flexor_2014().validate().unwrap();
        assert_relative_eq!(
            c.f_mtc[0],
            hill_core::serial_elastic::force(&m, 0.26 - expected[0]),
            max_relative = 1e-9
        );
        assert_eq!(c.q, [0.66, 0.12]);
        assert_eq!(c.limits, [0, 0]);
    }

    #[test]
    fn rates_land_on_the_banks_own_step() {
        let mut inst = flexor_and_extensor(&[("activation", "first-order")], 2);
        let bank = inst.bank.clone();
        let c = &mut inst.columns;
        c.length.copy_from_slice(&[0.26, 0.25]);
        c.velocity.copy_from_slice(&[-0.3, 0.2]);
        c.ctrl.copy_from_slice(&[1.0, 0.0]);
        c.l_ce.copy_from_slice(&[0.085, 0.07]);
        c.act.copy_from_slice(&[0.2, 0.5]);
        let (l0, a0) = (c.l_ce.clone(), c.act.clone());
        let dt = 2e-3;
        inst.step(dt).unwrap();
        let (mut l1, mut a1) = (l0.clone(), a0.clone());
        let kin = Kinematics { l_mtc: &[0.26, 0.25], dot_l_mtc: &[-0.3, 0.2] };
        let state = State { l_ce: &mut l1, act: &mut a1 };
        bank.step(dt, &Path::Linear { start: kin }, &[1.0, 0.0], state, Report::default()).unwrap();
        let c = &inst.columns;
        for i in 0..2 {
            assert_relative_eq!(l0[i] + dt * c.dot_l_ce[i], l1[i], max_relative = 1e-14);
            assert_relative_eq!(a0[i] + dt * c.dot_act[i], a1[i], max_relative = 1e-14);
        }
        // The activity of MuJoCo's muscle activation is the state itself, inside [q_0, 1].
        assert_eq!(c.q, [0.2, 0.5]);
        assert_eq!(inst.bank.variant(), ModelVariant::Haeufle2014);
    }

    #[test]
    fn a_control_outside_the_drive_range_is_clamped_and_reported() {
        let mut inst = flexor_and_extensor(&[], 1);
        let c = &mut inst.columns;
        c.length.copy_from_slice(&[0.26, 0.25]);
        c.ctrl.copy_from_slice(&[0.0, 1.5]);
        inst.step(1e-3).unwrap();
        assert_eq!(inst.columns.q, [0.001, 1.0]);
        assert_eq!(inst.columns.limits, [CTRL_CLAMPED, CTRL_CLAMPED]);
        inst.columns.ctrl[0] = f64::NAN;
        let err = inst.step(1e-3).unwrap_err();
        assert_eq!(err.index, 0);
        assert!(err.error.to_string().starts_with("invalid input q = NaN"), "{}", err.error);
    }

    #[test]
    fn a_slack_mtc_starts_without_equilibrium_and_says_so() {
        let mut inst = flexor_and_extensor(&[], 1);
        let c = &mut inst.columns;
        c.length.copy_from_slice(&[0.16, 0.25]);
        c.ctrl.copy_from_slice(&[0.5, 0.5]);
        inst.step(1e-3).unwrap();
        assert_eq!(
            inst.columns.limits[0] & Limits::NO_EQUILIBRIUM.bits(),
            Limits::NO_EQUILIBRIUM.bits()
        );
        assert_eq!(inst.columns.l_ce[0], 0.08);
    }

    #[test]
    fn bad_actuators_are_named_by_position() {
        let c = config(&[("per_actuator", "F_max")]);
        let rows = [[1000.0], [-5.0]];
        let actuators = [
            Actuator { id: 0, actdim: 1, user: &rows[0] },
            Actuator { id: 1, actdim: 1, user: &rows[1] },
        ];
        let err = Instance::new(&c, &actuators).unwrap_err();
        assert_eq!(err.index, Some(1));
        assert!(err.error.to_string().starts_with("invalid parameter F_max = -5"), "{}", err.error);
    }

    #[test]
    fn reset_zeroes_the_columns_and_keeps_the_actuators() {
        let mut inst = flexor_and_extensor(&[], 1);
        inst.columns.length.copy_from_slice(&[0.26, 0.25]);
        inst.columns.ctrl.copy_from_slice(&[0.5, 0.5]);
        inst.step(1e-3).unwrap();
        let copy = inst.clone();
        inst.reset();
        assert_eq!(inst.columns, Columns::zeroed(vec![3, 5]));
        inst.copy_columns_from(&copy);
        assert_eq!(inst.columns, copy.columns);
    }
}
