//! Haeufle et al. (2014) muscles native in MuJoCo: the actuator plugin `hill.muscle`.
//!
//! The library this crate builds (`libhill_mujoco.so`) registers the plugin when it is
//! loaded (`mj_loadPluginLibrary`; `import hill.mujoco` does it in Python). Every actuator
//! that names a `hill.muscle` instance becomes a Haeufle muscle–tendon complex on its
//! tendon; all actuators of one instance are advanced together, as one batch, by
//! hill-core's [`MuscleBank`](hill_core::bank::MuscleBank):
//!
//! * **state** in MuJoCo's `act` (`actdim="1"`: `l_CE` in m; `actdim="2"` with activation
//!   dynamics: `l_CE`, then the activation state), so `mj_resetData`, keyframes,
//!   `mj_getState`/`mj_setState`, `mj_copyData` and `mujoco.rollout` carry it; an `l_CE`
//!   of 0 (after a reset) starts from the static equilibrium at the first step;
//! * **per step** (`actuator_act_dot`) the bank advances each muscle over
//!   `m->opt.timestep` along the linear path of `l_MTC = offset + actuator_length` from
//!   the current length and velocity, and sets `act_dot = (new − old)/timestep` so that
//!   MuJoCo's own update of `act` lands on the bank's result (under RK4 per stage);
//! * **force** (`compute`): `actuator_force = −F_MTC` of the state at the start of the
//!   step (MuJoCo's actuator force is positive when it lengthens the tendon).
//!
//! The instance's attributes ([`config::ATTRIBUTES`]) are the muscle parameters (defaults:
//! the 2014 flexor), `variant`, `activation` (`none`: the control is the activity `q`;
//! `first-order`: MuJoCo's own muscle activation with `tau_act`, `tau_deact`,
//! `tau_smooth`; `hatze`: the control is the stimulation), `offset`, `substeps`, and
//! `per_actuator` with `user_offset`: the quantities each actuator carries in its `user`
//! data. See [`config`] for an example.
//!
//! `plugin.c` is the MuJoCo side (registration, callbacks, `mjModel`/`mjData` access,
//! compiled against the MuJoCo headers in `mujoco/include`); [`ffi`] is the C ABI it calls
//! (the crate's only `unsafe`); [`instance`] the muscles of one instance.

pub mod config;
pub mod ffi;
pub mod instance;

pub use instance::CTRL_CLAMPED;

/// The `mjVERSION_HEADER` of the MuJoCo headers `plugin.c` was compiled against
/// (`major · 10⁶ + minor · 10³ + patch`); the plugin registers itself only with a MuJoCo of
/// the same major and minor version.
pub const MUJOCO_HEADER_VERSION: i32 = parse_version(env!("HILL_MUJOCO_HEADER_VERSION"));

/// Parse the decimal digits of `text` at compile time.
const fn parse_version(text: &str) -> i32 {
    let bytes = text.as_bytes();
    let mut value = 0;
    let mut i = 0;
    while i < bytes.len() {
        assert!(bytes[i].is_ascii_digit(), "mjVERSION_HEADER is a decimal number");
        value = value * 10 + (bytes[i] - b'0') as i32;
        i += 1;
    }
    value
}
