//! `serde` support (feature `serde`): the public data types as their files and front ends
//! name them.
//!
//! - [`MuscleParams`] is a map with the code names of docs/reference/model.md#muscle-parameters
//!   ([`MuscleParams::NAMES`]: `F_max`, `l_CEopt`, …) — the keys of a `[flexor]` section of a
//!   parameter file;
//! - [`ArmParams`] is a map with the names of docs/reference/arm-scenario.md#arm-field-names
//!   ([`ArmParams::KEYS`]: `I`, `q_flex`, `flex_lmtc` as an array of 3, `activation` as a name,
//!   `hatze_m`, …);
//! - [`ArmScenario`] is `{"flexor": …, "extensor": …, "arm": …}`;
//! - [`ModelVariant`], [`ActivationModel`] and [`Branch`] are their names (`haeufle2014`,
//!   `first-order`, `eccentric`), [`Flags`] a list of flag names (`[]` when none);
//! - [`Summary`], [`MtcInput`] and [`MtcOutput`] derive their impls (the latter two with
//!   the CLI's column names `l_CE`, `F_MTC`, `dot_l_CE`, …).
//!
//! Deserializing checks names and shapes, not values: call [`MuscleParams::validate`] or
//! [`ArmScenario::model`] afterwards, as for any other source of parameters. Every map
//! must be complete (a missing key is an error); unknown keys are errors.

use core::fmt;

use serde::de::{self, Deserialize, DeserializeSeed, Deserializer, MapAccess, SeqAccess, Visitor};
use serde::ser::{Serialize, SerializeMap, SerializeSeq, Serializer};

use crate::activation::ActivationModel;
use crate::arm::{ArmParams, ArmScenario, Geometry};
use crate::contraction::{Branch, Flags, ModelVariant};
use crate::params::MuscleParams;

/// Implement `Serialize`/`Deserialize` for a unit enum as its `name()`.
macro_rules! by_name {
    ($ty:ty, $expecting:literal, $from:expr) => {
        impl Serialize for $ty {
            fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.name())
            }
        }

        impl<'de> Deserialize<'de> for $ty {
            fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
                struct V;
                impl Visitor<'_> for V {
                    type Value = $ty;
                    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                        f.write_str($expecting)
                    }
                    fn visit_str<E: de::Error>(self, v: &str) -> Result<$ty, E> {
                        let from: fn(&str) -> Option<$ty> = $from;
                        from(v).ok_or_else(|| E::invalid_value(de::Unexpected::Str(v), &self))
                    }
                }
                d.deserialize_str(V)
            }
        }
    };
}

by_name!(ModelVariant, "a model name: haeufle2014 or previous", ModelVariant::from_name);
by_name!(
    ActivationModel,
    "an activation model: none, first-order or hatze",
    ActivationModel::from_name
);
by_name!(Branch, "a branch: concentric or eccentric", |n| {
    [Branch::Concentric, Branch::Eccentric].into_iter().find(|b| b.name() == n)
});

impl Serialize for Flags {
    /// Serialize as the list of the set flags' names.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.names().count()))?;
        for name in self.names() {
            seq.serialize_element(name)?;
        }
        seq.end()
    }
}

impl<'de> Deserialize<'de> for Flags {
    /// Deserialize from a list of flag names.
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = Flags;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a list of flag names")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Flags, A::Error> {
                let mut flags = Flags::NONE;
                while let Some(flag) = seq.next_element_seed(FlagName)? {
                    flags |= flag;
                }
                Ok(flags)
            }
        }
        d.deserialize_seq(V)
    }
}

/// The position of a key in a list of names, read from a transient or borrowed string.
struct KeyIn(&'static [&'static str]);

impl<'de> DeserializeSeed<'de> for KeyIn {
    type Value = usize;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<usize, D::Error> {
        d.deserialize_str(self)
    }
}

impl Visitor<'_> for KeyIn {
    type Value = usize;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "one of {:?}", self.0)
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<usize, E> {
        self.0.iter().position(|n| *n == v).ok_or_else(|| E::unknown_field(v, self.0))
    }
}

/// One flag, read from its name.
struct FlagName;

impl<'de> DeserializeSeed<'de> for FlagName {
    type Value = Flags;
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<Flags, D::Error> {
        d.deserialize_str(self)
    }
}

impl Visitor<'_> for FlagName {
    type Value = Flags;
    fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("a flag name")
    }
    fn visit_str<E: de::Error>(self, v: &str) -> Result<Flags, E> {
        Flags::from_name(v).ok_or_else(|| E::invalid_value(de::Unexpected::Str(v), &self))
    }
}

impl Serialize for MuscleParams {
    /// Serialize as a map of the code names of docs/reference/model.md#muscle-parameters
    /// ([`MuscleParams::NAMES`]).
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(MuscleParams::NAMES.len()))?;
        for name in MuscleParams::NAMES {
            map.serialize_entry(name, &self.get(name).unwrap_or(f64::NAN))?;
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for MuscleParams {
    /// Deserialize from a map with every one of [`MuscleParams::NAMES`].
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = MuscleParams;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map of the muscle parameters F_max, l_CEopt, …")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<MuscleParams, A::Error> {
                let mut p = MuscleParams::flexor_2014();
                let mut seen = [false; MuscleParams::NAMES.len()];
                while let Some(i) = map.next_key_seed(KeyIn(&MuscleParams::NAMES))? {
                    let name = MuscleParams::NAMES[i];
                    once(&mut seen, i, name)?;
                    if let Some(slot) = p.get_mut(name) {
                        *slot = map.next_value()?;
                    }
                }
                complete(&seen, &MuscleParams::NAMES)?;
                Ok(p)
            }
        }
        d.deserialize_map(V)
    }
}

/// Mark key `i` as seen, or return the duplicate-field error.
fn once<E: de::Error>(seen: &mut [bool], i: usize, name: &'static str) -> Result<(), E> {
    if core::mem::replace(&mut seen[i], true) { Err(E::duplicate_field(name)) } else { Ok(()) }
}

/// Return the missing-field error for the first key not seen.
fn complete<E: de::Error>(seen: &[bool], names: &'static [&'static str]) -> Result<(), E> {
    match seen.iter().position(|s| !s) {
        Some(i) => Err(E::missing_field(names[i])),
        None => Ok(()),
    }
}

impl Serialize for ArmParams {
    /// Serialize as a map of the names of docs/reference/arm-scenario.md#arm-field-names
    /// ([`ArmParams::KEYS`]).
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(ArmParams::KEYS.len()))?;
        for key in ArmParams::KEYS {
            match key {
                "flex_lmtc" => map.serialize_entry(key, &self.flex_lmtc)?,
                "ext_lmtc" => map.serialize_entry(key, &self.ext_lmtc)?,
                "activation" => map.serialize_entry(key, &self.activation)?,
                "geometry" => map.serialize_entry(key, self.geometry.name())?,
                _ => map.serialize_entry(key, &self.get(key).unwrap_or(f64::NAN))?,
            }
        }
        map.end()
    }
}

impl<'de> Deserialize<'de> for ArmParams {
    /// Deserialize from a map with every one of [`ArmParams::KEYS`].
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ArmParams;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map of the arm parameters I, q_flex, …")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ArmParams, A::Error> {
                let mut p = ArmParams::default();
                let mut seen = [false; ArmParams::KEYS.len()];
                while let Some(i) = map.next_key_seed(KeyIn(&ArmParams::KEYS))? {
                    once(&mut seen, i, ArmParams::KEYS[i])?;
                    match ArmParams::KEYS[i] {
                        "flex_lmtc" => p.flex_lmtc = map.next_value()?,
                        "ext_lmtc" => p.ext_lmtc = map.next_value()?,
                        "activation" => p.activation = map.next_value()?,
                        "geometry" => {
                            let name: &str = map.next_value()?;
                            p.geometry = Geometry::from_name(name).ok_or_else(|| {
                                de::Error::custom(format_args!(
                                    "unknown geometry `{name}` (expected polynomials or sites)"
                                ))
                            })?;
                        }
                        name => {
                            if let Some(slot) = p.get_mut(name) {
                                *slot = map.next_value()?;
                            }
                        }
                    }
                }
                complete(&seen, &ArmParams::KEYS)?;
                Ok(p)
            }
        }
        d.deserialize_map(V)
    }
}

impl Serialize for ArmScenario {
    /// Serialize as `{"flexor": …, "extensor": …, "arm": …}`.
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut map = s.serialize_map(Some(3))?;
        map.serialize_entry("flexor", &self.flexor)?;
        map.serialize_entry("extensor", &self.extensor)?;
        map.serialize_entry("arm", &self.arm)?;
        map.end()
    }
}

impl<'de> Deserialize<'de> for ArmScenario {
    /// Deserialize from `{"flexor": …, "extensor": …, "arm": …}` (all three required).
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        const SECTIONS: [&str; 3] = ["flexor", "extensor", "arm"];
        struct V;
        impl<'de> Visitor<'de> for V {
            type Value = ArmScenario;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("a map with flexor, extensor and arm")
            }
            fn visit_map<A: MapAccess<'de>>(self, mut map: A) -> Result<ArmScenario, A::Error> {
                let mut s = ArmScenario::default();
                let mut seen = [false; 3];
                while let Some(i) = map.next_key_seed(KeyIn(&SECTIONS))? {
                    once(&mut seen, i, SECTIONS[i])?;
                    match i {
                        0 => s.flexor = map.next_value()?,
                        1 => s.extensor = map.next_value()?,
                        _ => s.arm = map.next_value()?,
                    }
                }
                complete(&seen, &SECTIONS)?;
                Ok(s)
            }
        }
        d.deserialize_map(V)
    }
}
