//! Reading a parameter file onto a scenario.

use std::path::Path;

use hill_core::arm::Geometry;
use hill_core::{ActivationModel, ArmParams, ArmScenario, HillError, ModelVariant, MuscleParams};
use toml::Spanned;
use toml::de::{DeTable, DeValue};

use crate::ParamsFileError as E;
use crate::keys::{SECTIONS, closest, keys_of};

/// Apply the TOML parameter file `text` to `base` and validate the result.
///
/// Sections `[flexor]`, `[extensor]` (keys [`crate::MUSCLE_KEYS`]) and `[arm]` (keys
/// [`crate::ARM_KEYS`]) are optional, and so is every key: a missing key keeps `base`'s
/// value. Integers are accepted wherever a number is expected.
///
/// # Errors
/// [`E::Syntax`] (with line and column), [`E::UnknownSection`], [`E::KeyOutsideSection`],
/// [`E::UnknownKey`] (with the closest valid key), [`E::WrongType`], [`E::UnknownActivation`],
/// and [`E::Invalid`] with the core's message when the model rejects a value
/// (`MuscleParams::validate`, `ArmScenario::model`).
///
/// # Examples
/// ```
/// use hill_core::ArmScenario;
/// let err = hill_io::parse_params("[flexor]\nF_mx = 1\n", &ArmScenario::default()).unwrap_err();
/// assert_eq!(err.to_string(), "line 2: unknown key `F_mx` in [flexor]; did you mean `F_max`?");
/// ```
pub fn parse_params(text: &str, base: &ArmScenario) -> Result<ArmScenario, E> {
    let doc = DeTable::parse(text).map_err(|e| syntax(text, &e))?;
    let mut reader = Reader { text, set: Vec::new() };
    let mut s = *base;
    for (key, value) in in_file_order(doc.get_ref()) {
        let (name, line) = (key.get_ref().as_ref(), reader.line(key));
        let Some(section) = SECTIONS.into_iter().find(|s| *s == name) else {
            return Err(match value.get_ref() {
                DeValue::Table(_) => E::UnknownSection {
                    section: name.to_owned(),
                    line,
                    suggestion: closest(name, SECTIONS),
                },
                _ => E::KeyOutsideSection { key: name.to_owned(), line },
            });
        };
        let DeValue::Table(table) = value.get_ref() else {
            return Err(wrong_type("", name, reader.line(value), "a table", value));
        };
        match section {
            "arm" => reader.arm(table, &mut s.arm)?,
            "flexor" => reader.muscle("flexor", table, &mut s.flexor)?,
            _ => reader.muscle("extensor", table, &mut s.extensor)?,
        }
    }
    reader.validate(&s)?;
    Ok(s)
}

/// Read the parameter file at `path` onto the default scenario ([`ArmScenario::default`]).
///
/// # Errors
/// [`E::Read`] naming the path if the file cannot be read; otherwise the errors of
/// [`parse_params`], wrapped in [`E::InFile`] with the path.
pub fn load_params(path: impl AsRef<Path>) -> Result<ArmScenario, E> {
    let path = path.as_ref();
    let text = std::fs::read_to_string(path)
        .map_err(|source| E::Read { path: path.to_path_buf(), source })?;
    parse_params(&text, &ArmScenario::default())
        .map_err(|e| E::InFile { path: path.to_path_buf(), error: Box::new(e) })
}

pub(crate) type Entry<'a, 'i> = (&'a Spanned<std::borrow::Cow<'i, str>>, &'a Spanned<DeValue<'i>>);

/// Return the entries of `table` in the order they appear in the file.
pub(crate) fn in_file_order<'a, 'i>(table: &'a DeTable<'i>) -> Vec<Entry<'a, 'i>> {
    let mut entries: Vec<_> = table.iter().collect();
    entries.sort_by_key(|(k, _)| k.span().start);
    entries
}

pub(crate) fn syntax(text: &str, e: &toml::de::Error) -> E {
    let (line, column) = line_column(text, e.span().map_or(0, |s| s.start));
    E::Syntax { line, column, message: e.message().trim().to_owned() }
}

/// Return the 1-based line and column (in chars) of byte offset `at`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let before = text.get(..at).unwrap_or(text);
    let line_start = before.rfind('\n').map_or(0, |i| i + 1);
    let line = before.matches('\n').count() + 1;
    (line, before[line_start..].chars().count() + 1)
}

fn describe(v: &DeValue<'_>) -> String {
    match v {
        DeValue::Array(a) => format!("an array of {} items", a.len()),
        other => {
            let t = other.type_str();
            let article = if t.starts_with(['a', 'e', 'i', 'o', 'u']) { "an" } else { "a" };
            format!("{article} {t}")
        }
    }
}

pub(crate) fn wrong_type(
    section: &'static str,
    key: &str,
    line: usize,
    expected: &'static str,
    v: &Spanned<DeValue<'_>>,
) -> E {
    E::WrongType { section, key: key.to_owned(), line, expected, found: describe(v.get_ref()) }
}

/// Return the current code name of muscle key `name` (a deprecated `v_*` spelling becomes
/// the `nu_*` name it stands for; see `MuscleParams::DEPRECATED_NAMES`).
fn canonical_muscle_key(name: &str) -> &str {
    MuscleParams::DEPRECATED_NAMES.iter().find(|(old, _)| *old == name).map_or(name, |(_, new)| new)
}

/// Parsing state: the text (for line numbers) and which keys the file set, where.
pub(crate) struct Reader<'t> {
    pub(crate) text: &'t str,
    pub(crate) set: Vec<(&'static str, String, usize)>,
}

impl Reader<'_> {
    pub(crate) fn line<T>(&self, spanned: &Spanned<T>) -> usize {
        line_column(self.text, spanned.span().start).0
    }

    fn unknown(&self, section: &'static str, key: &str, line: usize) -> E {
        E::UnknownKey {
            section,
            key: key.to_owned(),
            line,
            suggestion: closest(key, keys_of(section)),
        }
    }

    pub(crate) fn number(
        &self,
        section: &'static str,
        key: &str,
        v: &Spanned<DeValue<'_>>,
    ) -> Result<f64, E> {
        let x = match v.get_ref() {
            DeValue::Float(x) => x.as_str().parse().ok(),
            DeValue::Integer(i) if i.radix() == 10 => i.as_str().parse().ok(),
            DeValue::Integer(i) => {
                i64::from_str_radix(i.as_str(), i.radix()).ok().map(|i| i as f64)
            }
            _ => None,
        };
        x.ok_or_else(|| wrong_type(section, key, self.line(v), "a number", v))
    }

    pub(crate) fn muscle(
        &mut self,
        section: &'static str,
        table: &DeTable<'_>,
        p: &mut MuscleParams,
    ) -> Result<(), E> {
        for (key, value) in in_file_order(table) {
            let (name, line) = (key.get_ref().as_ref(), self.line(key));
            let x = self.number(section, name, value);
            let slot = p.get_mut(name).ok_or_else(|| self.unknown(section, name, line))?;
            *slot = x?;
            self.set.push((section, canonical_muscle_key(name).to_owned(), line));
        }
        Ok(())
    }

    fn arm(&mut self, table: &DeTable<'_>, arm: &mut ArmParams) -> Result<(), E> {
        for (key, value) in in_file_order(table) {
            let (name, line) = (key.get_ref().as_ref(), self.line(key));
            match name {
                "activation" => arm.activation = self.activation(value)?,
                "geometry" => arm.geometry = self.geometry(value)?,
                "flex_lmtc" => arm.flex_lmtc = self.coefficients(name, value)?,
                "ext_lmtc" => arm.ext_lmtc = self.coefficients(name, value)?,
                _ if name.contains('[') => return Err(self.unknown("arm", name, line)),
                _ => {
                    let x = self.number("arm", name, value);
                    *arm.get_mut(name).ok_or_else(|| self.unknown("arm", name, line))? = x?;
                }
            }
            self.set.push(("arm", name.to_owned(), line));
        }
        Ok(())
    }

    fn coefficients(&self, key: &str, v: &Spanned<DeValue<'_>>) -> Result<[f64; 3], E> {
        let expected = "an array of 3 numbers";
        let items = match v.get_ref() {
            DeValue::Array(a) if a.len() == 3 => a,
            _ => return Err(wrong_type("arm", key, self.line(v), expected, v)),
        };
        let mut c = [0.0; 3];
        for (c, item) in c.iter_mut().zip(items.iter()) {
            *c = self
                .number("arm", key, item)
                .map_err(|_| wrong_type("arm", key, self.line(item), expected, item))?;
        }
        Ok(c)
    }

    fn geometry(&self, v: &Spanned<DeValue<'_>>) -> Result<Geometry, E> {
        let line = self.line(v);
        let expected = "a string (\"polynomials\" or \"sites\")";
        match v.get_ref() {
            DeValue::String(name) => Geometry::from_name(name)
                .ok_or_else(|| wrong_type("arm", "geometry", line, expected, v)),
            _ => Err(wrong_type("arm", "geometry", line, expected, v)),
        }
    }

    fn activation(&self, v: &Spanned<DeValue<'_>>) -> Result<ActivationModel, E> {
        let line = self.line(v);
        let DeValue::String(name) = v.get_ref() else {
            let expected = "a string (\"none\", \"first-order\", \"hatze\" or \"umberger\")";
            return Err(wrong_type("arm", "activation", line, expected, v));
        };
        ActivationModel::from_name(name)
            .ok_or_else(|| E::UnknownActivation { name: name.to_string(), line })
    }

    /// Validate with the core: each muscle, then the arm (`ArmScenario::model`).
    fn validate(&self, s: &ArmScenario) -> Result<(), E> {
        for (section, p) in [("flexor", &s.flexor), ("extensor", &s.extensor)] {
            p.validate().map_err(|e| self.invalid(section, e))?;
        }
        s.model(ModelVariant::default()).map(|_| ()).map_err(|e| self.invalid("arm", e))
    }

    pub(crate) fn invalid(&self, section: &'static str, error: HillError) -> E {
        let name = match error {
            HillError::InvalidParameter { name, .. } => Some(name),
            _ => None,
        };
        let line = self
            .set
            .iter()
            .rev()
            .find(|(s, k, _)| *s == section && Some(k.as_str()) == name)
            .map(|(_, _, line)| *line);
        E::Invalid { section, line, error }
    }
}
