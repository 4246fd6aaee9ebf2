//! The parameter file of a driven muscle (`hill drive --params`): a `[muscle]` section with the
//! keys of `[flexor]` (code names of docs/reference/model.md#muscle-parameters) and an `[energy]`
//! section ([`crate::ENERGY_KEYS`]): the energy model, the values its defaults are built from
//! (`FT`, `rho`, `tension`, `v_max_ST`) and single-value overrides (`h_AM`, `S`, …, `mass`).
//! Missing keys keep the GM of the plantarflexion experiment and the defaults of
//! docs/reference/energy.md#energy-parameters.
//!
//! ```
//! let f = hill_io::parse_driven_params("[muscle]\nF_max = 1000\n[energy]\nmodel = \"umberger2003\"\nS = 1.5\n")?;
//! assert_eq!(f.muscle.f_max, 1000.0);
//! assert_eq!(f.energy.model, hill_core::energy::EnergyModel::Umberger2003);
//! assert_eq!(f.energy_overrides, [("S", 1.5)]);
//! # Ok::<(), hill_io::ParamsFileError>(())
//! ```

use std::path::Path;

use hill_core::MuscleParams;
use hill_core::driven::plantarflexion;
use hill_core::energy::{EnergyModel, EnergyParams, EnergySpec};
use toml::de::{DeTable, DeValue};

use crate::ParamsFileError as E;
use crate::keys::closest;
use crate::parse::{Reader, in_file_order, syntax, wrong_type};

/// The contents of a driven-muscle parameter file.
#[derive(Debug, Clone, PartialEq)]
pub struct DrivenParamsFile {
    /// The muscle (default: the plantarflexion experiment's GM).
    pub muscle: MuscleParams,
    /// How the heat-model defaults are built.
    pub energy: EnergySpec,
    /// Heat-model parameters set explicitly (code names of `EnergyParams::NAMES`).
    pub energy_overrides: Vec<(&'static str, f64)>,
}

/// Parse a driven-muscle parameter file.
///
/// # Errors
/// As [`crate::parse_params`]: syntax, unknown sections or keys (with suggestions), wrong
/// types, and the core's validation of the muscle and the energy parameters.
pub fn parse_driven_params(text: &str) -> Result<DrivenParamsFile, E> {
    let doc = DeTable::parse(text).map_err(|e| syntax(text, &e))?;
    let mut reader = Reader { text, set: Vec::new() };
    let mut f = DrivenParamsFile {
        muscle: plantarflexion::gm_params(),
        energy: EnergySpec::default(),
        energy_overrides: Vec::new(),
    };
    for (key, value) in in_file_order(doc.get_ref()) {
        let (name, line) = (key.get_ref().as_ref(), reader.line(key));
        let DeValue::Table(table) = value.get_ref() else {
            return Err(E::KeyOutsideSection { key: name.to_owned(), line });
        };
        match name {
            "muscle" => reader.muscle("muscle", table, &mut f.muscle)?,
            "energy" => energy(&mut reader, table, &mut f)?,
            _ => {
                return Err(E::UnknownSection {
                    section: name.to_owned(),
                    line,
                    suggestion: closest(name, ["muscle", "energy"]),
                });
            }
        }
    }
    f.muscle.validate().map_err(|e| reader.invalid("muscle", e))?;
    let mut p = f
        .energy
        .params(f.muscle.f_max, f.muscle.l_ce_opt)
        .map_err(|e| reader.invalid("energy", e))?;
    for &(name, x) in &f.energy_overrides {
        if let Some(slot) = p.get_mut(name) {
            *slot = x;
        }
    }
    p.validate().map_err(|e| reader.invalid("energy", e))?;
    Ok(f)
}

fn energy(reader: &mut Reader<'_>, table: &DeTable<'_>, f: &mut DrivenParamsFile) -> Result<(), E> {
    for (key, value) in in_file_order(table) {
        let (name, line) = (key.get_ref().as_ref(), reader.line(key));
        if name == "model" {
            let expected = "a string (\"haeufle2020\" or \"umberger2003\")";
            let model = match value.get_ref() {
                DeValue::String(s) => EnergyModel::from_name(s),
                _ => None,
            };
            f.energy.model = model
                .ok_or_else(|| wrong_type("energy", name, reader.line(value), expected, value))?;
        } else if let Some(slot) = f.energy.get_mut(name) {
            *slot = reader.number("energy", name, value)?;
        } else if let Some(&code) = EnergyParams::NAMES.iter().find(|n| **n == name) {
            let x = reader.number("energy", name, value)?;
            f.energy_overrides.push((code, x));
        } else {
            return Err(E::UnknownKey {
                section: "energy",
                key: name.to_owned(),
                line,
                suggestion: closest(name, crate::keys::keys_of("energy")),
            });
        }
        reader.set.push(("energy", name.to_owned(), line));
    }
    Ok(())
}

/// Read a driven-muscle parameter file.
///
/// # Errors
/// [`E::Read`] naming the path, else the errors of [`parse_driven_params`] in [`E::InFile`].
pub fn load_driven_params(path: impl AsRef<Path>) -> Result<DrivenParamsFile, E> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|source| E::Read { path: path.to_path_buf(), source })?;
    parse_driven_params(&text)
        .map_err(|e| E::InFile { path: path.to_path_buf(), error: Box::new(e) })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn errors_name_the_key_and_line() {
        let e = parse_driven_params("[energy]\nFT = 2\n").unwrap_err();
        assert_eq!(e.to_string(), "line 2: [energy] invalid parameter FT = 2: must be in [0, 1]");
        let e = parse_driven_params("[energy]\nmas = 1\n").unwrap_err();
        assert_eq!(e.to_string(), "line 2: unknown key `mas` in [energy]; did you mean `mass`?");
        let e = parse_driven_params("[energi]\n").unwrap_err();
        assert!(e.to_string().contains("did you mean [energy]"), "{e}");
        let e = parse_driven_params("[energy]\nmodel = \"x\"\n").unwrap_err();
        assert!(e.to_string().contains("haeufle2020"), "{e}");
        let e = parse_driven_params("[muscle]\nF_max = -1\n").unwrap_err();
        assert!(e.to_string().starts_with("line 2: [muscle] invalid parameter F_max = -1"), "{e}");
    }

    #[test]
    fn empty_file_is_the_gm() {
        let f = parse_driven_params("").unwrap();
        assert_eq!(f.muscle, plantarflexion::gm_params());
        assert_eq!(f.energy, EnergySpec::default());
    }
}
