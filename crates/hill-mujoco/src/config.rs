//! The configuration of one `hill.muscle` instance: the MJCF `<config>` attributes its
//! actuators share, and the numbers each actuator carries in its own `user` data.
//!
//! ```xml
//! <extension>
//!   <plugin plugin="hill.muscle">
//!     <instance name="arm">
//!       <config key="activation" value="first-order"/>
//!       <config key="per_actuator" value="F_max l_CEopt l_SEE0 DeltaF_SEE0"/>
//!     </instance>
//!   </plugin>
//! </extension>
//! <size nuser_actuator="4"/>
//! <actuator>
//!   <plugin name="biceps" instance="arm" tendon="biceps" actdim="2" user="1420 0.092 0.172 568"/>
//! </actuator>
//! ```
//!
//! Every muscle parameter (code names of `MuscleParams::NAMES`) is an attribute whose
//! default is the 2014 flexor's value; `per_actuator` lists the quantities read from each
//! actuator's `user[user_offset..]` instead, in that order.

use core::fmt;

use hill_core::activation::{ActivationDynamics, ActivationModel, Millard};
use hill_core::{Allowed, HillError, ModelVariant, MuscleParams};

/// Attribute `variant`: `haeufle2014` (default) or `previous`.
pub const VARIANT: &str = "variant";
/// Attribute `activation`: `none` (default), `first-order` or `hatze`.
pub const ACTIVATION: &str = "activation";
/// Attribute `tau_act` (s): first-order activation time constant (default 0.01).
pub const TAU_ACT: &str = "tau_act";
/// Attribute `tau_deact` (s): first-order deactivation time constant (default 0.04).
pub const TAU_DEACT: &str = "tau_deact";
/// Attribute `tau_smooth` (1): width of the blend between the two (default 0).
pub const TAU_SMOOTH: &str = "tau_smooth";
/// Attribute `offset` (m): `l_MTC = offset + actuator_length` (default 0).
pub const OFFSET: &str = "offset";
/// Attribute `substeps`: bank sub-steps per engine step, 1 to 64 (default 1).
pub const SUBSTEPS: &str = "substeps";
/// Attribute `per_actuator`: quantities read from each actuator's `user` data.
pub const PER_ACTUATOR: &str = "per_actuator";
/// Attribute `user_offset`: index of the first of them in `user` (default 0).
pub const USER_OFFSET: &str = "user_offset";

/// Every configuration attribute, in registration order: the muscle parameters
/// (`MuscleParams::NAMES`), then the instance settings.
pub const ATTRIBUTES: [&str; MuscleParams::NAMES.len() + SETTINGS.len()] = {
    let n = MuscleParams::NAMES.len();
    let mut all = [""; MuscleParams::NAMES.len() + SETTINGS.len()];
    let mut i = 0;
    while i < all.len() {
        all[i] = if i < n { MuscleParams::NAMES[i] } else { SETTINGS[i - n] };
        i += 1;
    }
    all
};

/// The instance settings, after the muscle parameters in [`ATTRIBUTES`].
const SETTINGS: [&str; 9] = [
    VARIANT,
    ACTIVATION,
    TAU_ACT,
    TAU_DEACT,
    TAU_SMOOTH,
    OFFSET,
    SUBSTEPS,
    PER_ACTUATOR,
    USER_OFFSET,
];

/// The activation names the `activation` attribute accepts and the model each selects.
const ACTIVATIONS: [(&str, ActivationModel); 3] = [
    ("none", ActivationModel::None),
    ("first-order", ActivationModel::Millard),
    ("hatze", ActivationModel::Hatze),
];

/// The quantities `per_actuator` may list: every muscle parameter and these.
const PER_ACTUATOR_EXTRA: [&str; 4] = [TAU_ACT, TAU_DEACT, TAU_SMOOTH, OFFSET];

/// An instance's configuration, parsed from its attributes.
#[derive(Debug, Clone, PartialEq)]
pub struct Config {
    /// The model variant of every muscle.
    pub variant: ModelVariant,
    /// The activation dynamics of every muscle (`first-order` is MuJoCo's own muscle
    /// activation, [`ActivationModel::Millard`]).
    pub activation: ActivationModel,
    /// The instance's muscle parameters (before the per-actuator numbers).
    pub params: MuscleParams,
    /// The instance's activation time constants.
    pub millard: Millard,
    /// The instance's `l_MTC` offset (m).
    pub offset: f64,
    /// Bank sub-steps per engine step.
    pub substeps: u32,
    /// The quantities read from each actuator's `user` data, in order.
    pub per_actuator: Vec<&'static str>,
    /// Index of the first of them in `user`.
    pub user_offset: usize,
}

/// One muscle of an instance: its parameters, activation dynamics and `l_MTC` offset.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MuscleSetup {
    /// The muscle parameters with the actuator's own numbers applied.
    pub params: MuscleParams,
    /// The activation dynamics with the actuator's own time constants applied.
    pub activation: ActivationDynamics,
    /// `l_MTC = offset + actuator_length` (m).
    pub offset: f64,
}

/// Where a configuration value came from (for messages).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    /// The instance attribute of this name.
    Attribute(&'static str),
    /// `user[index]` of the actuator, listed in `per_actuator`.
    User(usize),
}

impl fmt::Display for Source {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            Source::Attribute(name) => write!(f, "attribute {name}"),
            Source::User(i) => {
                write!(f, "user[{i}] of the actuator, listed in attribute {PER_ACTUATOR}")
            }
        }
    }
}

/// A configuration that cannot be used; the message names the attribute and its value.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum ConfigError {
    /// An attribute's value is not a number.
    NotANumber {
        /// The attribute.
        attribute: &'static str,
        /// Its text.
        value: String,
    },
    /// An attribute's value is not a whole number in range.
    NotAnInteger {
        /// The attribute.
        attribute: &'static str,
        /// Its text.
        value: String,
        /// The allowed range.
        range: (u32, u32),
    },
    /// An attribute's value is not one of the names it accepts.
    UnknownName {
        /// The attribute.
        attribute: &'static str,
        /// Its text.
        value: String,
        /// The accepted names.
        allowed: String,
    },
    /// `per_actuator` names something that is not a per-actuator quantity, or one twice.
    BadQuantity {
        /// The name.
        name: String,
        /// Whether it was listed twice (else it is unknown).
        duplicate: bool,
    },
    /// The actuators' `user` data is shorter than `per_actuator` needs.
    UserTooShort {
        /// `user_offset + len(per_actuator)`.
        needed: usize,
        /// The model's `nuser_actuator`.
        nuser: usize,
    },
    /// A parameter is out of range (the error names it, its value and the range).
    Invalid {
        /// The parameter error.
        error: HillError,
        /// Where the value came from.
        source: Source,
    },
    /// An actuator's `actdim` does not fit the activation dynamics.
    ActDim {
        /// The actuator's `actdim`.
        actdim: i32,
        /// The `actdim` the activation needs.
        expected: i32,
        /// The activation's name.
        activation: &'static str,
    },
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ConfigError::NotANumber { attribute, value } => {
                write!(f, "attribute {attribute} = {value:?} is not a number")
            }
            ConfigError::NotAnInteger { attribute, value, range: (lo, hi) } => {
                write!(
                    f,
                    "attribute {attribute} = {value:?}: must be a whole number in [{lo}, {hi}]"
                )
            }
            ConfigError::UnknownName { attribute, value, allowed } => {
                write!(f, "attribute {attribute} = {value:?}: must be one of {allowed}")
            }
            ConfigError::BadQuantity { name, duplicate: true } => {
                write!(f, "attribute {PER_ACTUATOR} lists {name:?} twice")
            }
            ConfigError::BadQuantity { name, duplicate: false } => write!(
                f,
                "attribute {PER_ACTUATOR} lists {name:?}, which is not a per-actuator quantity \
                 (a muscle parameter {} or one of {})",
                MuscleParams::NAMES.join(" "),
                PER_ACTUATOR_EXTRA.join(" ")
            ),
            ConfigError::UserTooShort { needed, nuser } => write!(
                f,
                "attributes {PER_ACTUATOR} and {USER_OFFSET} read user[0..{needed}], but the \
                 model has nuser_actuator = {nuser} (set <size nuser_actuator=\"{needed}\"/> and \
                 give each actuator its numbers in user)"
            ),
            ConfigError::Invalid { error, source } => write!(f, "{error} (from {source})"),
            ConfigError::ActDim { actdim, expected, activation } => write!(
                f,
                "actdim = {actdim}: must be {expected} with {ACTIVATION} = {activation:?} \
                 (act holds l_CE{})",
                if *expected > 1 { " and the activation state" } else { "" }
            ),
        }
    }
}

impl std::error::Error for ConfigError {}

impl Config {
    /// Parse the attribute values `values[i]` of [`ATTRIBUTES`]`[i]` (`None` or empty:
    /// the default).
    ///
    /// # Errors
    /// [`ConfigError`] naming the first attribute that cannot be parsed; parameter ranges
    /// are checked per muscle ([`Config::muscle`]).
    pub fn parse(values: &[Option<&str>]) -> Result<Self, ConfigError> {
        let get = |name: &str| {
            ATTRIBUTES
                .iter()
                .position(|a| *a == name)
                .and_then(|i| values.get(i).copied().flatten())
                .map(str::trim)
                .filter(|v| !v.is_empty())
        };
        let mut params = MuscleParams::flexor_2014();
        for name in MuscleParams::NAMES {
            if let Some(text) = get(name) {
                let slot = params.get_mut(name).expect("every code name has a field");
                *slot = number(attribute_name(name), text)?;
            }
        }
        let variant = match get(VARIANT) {
            None => ModelVariant::Haeufle2014,
            Some(text) => {
                ModelVariant::from_name(text).ok_or_else(|| ConfigError::UnknownName {
                    attribute: VARIANT,
                    value: text.into(),
                    allowed: ModelVariant::ALL.map(ModelVariant::name).join(", "),
                })?
            }
        };
        let activation = match get(ACTIVATION) {
            None => ActivationModel::None,
            Some(text) => {
                ACTIVATIONS.iter().find(|(n, _)| *n == text).map(|(_, m)| *m).ok_or_else(|| {
                    ConfigError::UnknownName {
                        attribute: ACTIVATION,
                        value: text.into(),
                        allowed: ACTIVATIONS.map(|(n, _)| n).join(", "),
                    }
                })?
            }
        };
        let mut millard = Millard::MUJOCO;
        let optional =
            |name: &'static str, default: f64| get(name).map_or(Ok(default), |t| number(name, t));
        millard.tau_act = optional(TAU_ACT, millard.tau_act)?;
        millard.tau_deact = optional(TAU_DEACT, millard.tau_deact)?;
        millard.smoothing = optional(TAU_SMOOTH, millard.smoothing)?;
        let offset = optional(OFFSET, 0.0)?;
        let substeps = get(SUBSTEPS).map_or(Ok(1), |t| integer(SUBSTEPS, t, (1, 64)))?;
        let user_offset =
            get(USER_OFFSET).map_or(Ok(0), |t| integer(USER_OFFSET, t, (0, 1 << 20)))?;
        let per_actuator = get(PER_ACTUATOR).map_or(Ok(Vec::new()), quantities)?;
        Ok(Config {
            variant,
            activation,
            params,
            millard,
            offset,
            substeps,
            per_actuator,
            user_offset: user_offset as usize,
        })
    }

    /// Return the name of the activation dynamics as the `activation` attribute spells it.
    pub fn activation_name(&self) -> &'static str {
        ACTIVATIONS.iter().find(|(_, m)| *m == self.activation).map_or("none", |(n, _)| n)
    }

    /// Return the `actdim` every actuator of the instance needs: 1 (`l_CE`) without
    /// activation dynamics, 2 (`l_CE` and the activation state) with them.
    pub fn actdim(&self) -> i32 {
        if self.activation == ActivationModel::None { 1 } else { 2 }
    }

    /// Check that `nuser` user numbers per actuator hold what `per_actuator` reads.
    ///
    /// # Errors
    /// [`ConfigError::UserTooShort`].
    pub fn check_user_size(&self, nuser: usize) -> Result<(), ConfigError> {
        let needed = if self.per_actuator.is_empty() {
            0
        } else {
            self.user_offset + self.per_actuator.len()
        };
        if needed > nuser {
            return Err(ConfigError::UserTooShort { needed, nuser });
        }
        Ok(())
    }

    /// Return the muscle of an actuator with `actdim` and user data `user`.
    ///
    /// # Errors
    /// [`ConfigError::ActDim`], [`ConfigError::UserTooShort`], or
    /// [`ConfigError::Invalid`] naming the first bad parameter and where it came from.
    pub fn muscle(&self, actdim: i32, user: &[f64]) -> Result<MuscleSetup, ConfigError> {
        if actdim != self.actdim() {
            return Err(ConfigError::ActDim {
                actdim,
                expected: self.actdim(),
                activation: self.activation_name(),
            });
        }
        self.check_user_size(user.len())?;
        let mut setup = MuscleSetup {
            params: self.params,
            activation: ActivationDynamics {
                millard: self.millard,
                ..ActivationDynamics::new(self.activation)
            },
            offset: self.offset,
        };
        for (k, &name) in self.per_actuator.iter().enumerate() {
            let value = user[self.user_offset + k];
            match name {
                TAU_ACT => setup.activation.millard.tau_act = value,
                TAU_DEACT => setup.activation.millard.tau_deact = value,
                TAU_SMOOTH => setup.activation.millard.smoothing = value,
                OFFSET => setup.offset = value,
                _ => *setup.params.get_mut(name).expect("per_actuator holds known names") = value,
            }
        }
        let invalid = |error: HillError| {
            let name = match error {
                HillError::InvalidParameter { name, .. } => name,
                _ => "",
            };
            let source = match self.per_actuator.iter().position(|n| *n == name) {
                Some(k) => Source::User(self.user_offset + k),
                None => Source::Attribute(attribute_name(name)),
            };
            ConfigError::Invalid { error, source }
        };
        setup.params.validate().map_err(invalid)?;
        setup.activation.validate().map_err(invalid)?;
        HillError::check_parameter(OFFSET, setup.offset, Allowed::Finite).map_err(invalid)?;
        Ok(setup)
    }
}

/// Return the attribute spelled `name` (the `'static` entry of [`ATTRIBUTES`]).
fn attribute_name(name: &str) -> &'static str {
    ATTRIBUTES.iter().copied().find(|a| *a == name).unwrap_or("?")
}

/// Parse the number `text` of attribute `attribute`.
fn number(attribute: &'static str, text: &str) -> Result<f64, ConfigError> {
    text.trim()
        .parse::<f64>()
        .map_err(|_| ConfigError::NotANumber { attribute, value: text.into() })
}

/// Parse the whole number `text` of attribute `attribute` in `range`.
fn integer(attribute: &'static str, text: &str, range: (u32, u32)) -> Result<u32, ConfigError> {
    let bad = || ConfigError::NotAnInteger { attribute, value: text.into(), range };
    let n: u32 = text.trim().parse().map_err(|_| bad())?;
    if n < range.0 || n > range.1 {
        return Err(bad());
    }
    Ok(n)
}

/// Parse the `per_actuator` list: whitespace-separated quantity names, each once.
fn quantities(text: &str) -> Result<Vec<&'static str>, ConfigError> {
    let mut out: Vec<&'static str> = Vec::new();
    for word in text.split_whitespace() {
        let known =
            MuscleParams::NAMES.iter().chain(&PER_ACTUATOR_EXTRA).copied().find(|n| *n == word);
        let Some(name) = known else {
            return Err(ConfigError::BadQuantity { name: word.into(), duplicate: false });
        };
        if out.contains(&name) {
            return Err(ConfigError::BadQuantity { name: word.into(), duplicate: true });
        }
        out.push(name);
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn values<'a>(pairs: &[(&str, &'a str)]) -> Vec<Option<&'a str>> {
        ATTRIBUTES.iter().map(|a| pairs.iter().find(|(k, _)| k == a).map(|(_, v)| *v)).collect()
    }

    #[test]
    fn the_muscle_parameters_come_first_in_code_name_order() {
        assert_eq!(ATTRIBUTES[..20], MuscleParams::NAMES);
    }

    #[test]
    fn defaults_are_the_2014_flexor_without_activation_dynamics() {
        let c = Config::parse(&values(&[])).unwrap();
        assert_eq!(c.params, MuscleParams::flexor_2014());
        assert_eq!(
            (c.variant, c.activation, c.actdim()),
            (ModelVariant::Haeufle2014, ActivationModel::None, 1)
        );
        assert_eq!(c.millard, Millard::MUJOCO);
        let m = c.muscle(1, &[]).unwrap();
        assert_eq!((m.params, m.offset), (MuscleParams::flexor_2014(), 0.0));
    }

    #[test]
    fn attributes_set_the_instance_and_user_data_each_actuator() {
        let c = Config::parse(&values(&[
            ("F_max", "1550"),
            ("variant", "previous"),
            ("activation", "first-order"),
            ("tau_act", "0.02"),
            ("per_actuator", "l_CEopt  tau_deact"),
            ("user_offset", "1"),
        ]))
        .unwrap();
        assert_eq!(
            (c.variant, c.activation, c.actdim()),
            (ModelVariant::Previous, ActivationModel::Millard, 2)
        );
        let m = c.muscle(2, &[9.0, 0.1, 0.05]).unwrap();
        assert_eq!((m.params.f_max, m.params.l_ce_opt), (1550.0, 0.1));
        assert_eq!((m.activation.millard.tau_act, m.activation.millard.tau_deact), (0.02, 0.05));
        assert_eq!(m.activation.model, ActivationModel::Millard);
    }

    #[test]
    fn bad_values_name_the_attribute_and_value() {
        let err = |pairs: &[(&str, &str)]| Config::parse(&values(pairs)).unwrap_err().to_string();
        assert_eq!(err(&[("F_max", "strong")]), "attribute F_max = \"strong\" is not a number");
        assert_eq!(
            err(&[("activation", "fast")]),
            "attribute activation = \"fast\": must be one of none, first-order, hatze"
        );
        assert!(err(&[("variant", "2014")]).contains("must be one of haeufle2014, previous"));
        assert!(
            err(&[("substeps", "0")])
                .contains("attribute substeps = \"0\": must be a whole number in [1, 64]")
        );
        assert!(
            err(&[("per_actuator", "F_max fmax")])
                .starts_with("attribute per_actuator lists \"fmax\"")
        );
        assert_eq!(
            err(&[("per_actuator", "F_max F_max")]),
            "attribute per_actuator lists \"F_max\" twice"
        );
    }

    #[test]
    fn out_of_range_parameters_say_where_they_came_from() {
        let c = Config::parse(&values(&[("per_actuator", "F_max")])).unwrap();
        let e = c.muscle(1, &[0.0]).unwrap_err().to_string();
        assert_eq!(
            e,
            "invalid parameter F_max = 0: must be finite and > 0 \
             (from user[0] of the actuator, listed in attribute per_actuator)"
        );
        let c = Config::parse(&values(&[("l_SEE0", "-0.1")])).unwrap();
        let e = c.muscle(1, &[]).unwrap_err().to_string();
        assert_eq!(
            e,
            "invalid parameter l_SEE0 = -0.1: must be finite and > 0 (from attribute l_SEE0)"
        );
        let c = Config::parse(&values(&[("activation", "first-order"), ("tau_act", "0")])).unwrap();
        assert!(c.muscle(2, &[]).unwrap_err().to_string().ends_with("(from attribute tau_act)"));
    }

    #[test]
    fn actdim_and_user_size_are_checked() {
        let c =
            Config::parse(&values(&[("activation", "hatze"), ("per_actuator", "F_max l_SEE0")]))
                .unwrap();
        assert_eq!(
            c.muscle(1, &[1.0, 1.0]).unwrap_err().to_string(),
            "actdim = 1: must be 2 with activation = \"hatze\" (act holds l_CE and the activation state)"
        );
        let e = c.muscle(2, &[1000.0]).unwrap_err().to_string();
        assert!(e.contains("read user[0..2], but the model has nuser_actuator = 1"), "{e}");
    }
}
