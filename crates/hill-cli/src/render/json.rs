//! JSON output with `serde_json`: whole documents indented ([`text`]), and documents of
//! many rows written row by row ([`Rows`]: `{"model": …, "rows": [` one compact object
//! per line `]}`), so that a large sweep or evaluation is never one `String`. Numbers are
//! exact in shortest round-trip form; non-finite numbers are written as `null`.

use std::io::Write;

use serde::Serialize;

use crate::error::CliError;

fn error(e: serde_json::Error) -> CliError {
    CliError::Write { path: None, source: e.into() }
}

/// A JSON value built by hand whose objects keep their key order (the drive and
/// plantarflexion documents, Jacobian rows); written through serde_json ([`Json::render`]).
#[derive(Debug, Clone, PartialEq)]
pub enum Json {
    /// `null`.
    Null,
    /// An integer.
    Int(u64),
    /// A number (`null` when not finite).
    Num(f64),
    /// A string.
    Str(String),
    /// An array.
    Arr(Vec<Json>),
    /// An object.
    Obj(Vec<(String, Json)>),
}

impl Json {
    /// Build an array of numbers.
    pub fn nums(xs: impl IntoIterator<Item = f64>) -> Json {
        Json::Arr(xs.into_iter().map(Json::Num).collect())
    }

    /// Build an array of strings.
    pub fn strs<S: Into<String>>(xs: impl IntoIterator<Item = S>) -> Json {
        Json::Arr(xs.into_iter().map(|s| Json::Str(s.into())).collect())
    }

    /// Return the value as indented JSON with a final newline.
    pub fn render(&self) -> String {
        // Serializing a `Json` into a `String` cannot fail: every key is a string.
        text(self).unwrap_or_default()
    }
}

impl Serialize for Json {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        use serde::ser::{SerializeMap, SerializeSeq};
        match self {
            Json::Null => s.serialize_unit(),
            Json::Int(i) => s.serialize_u64(*i),
            Json::Num(x) if x.is_finite() => s.serialize_f64(*x),
            Json::Num(_) => s.serialize_unit(),
            Json::Str(t) => s.serialize_str(t),
            Json::Arr(items) => {
                let mut seq = s.serialize_seq(Some(items.len()))?;
                for v in items {
                    seq.serialize_element(v)?;
                }
                seq.end()
            }
            Json::Obj(fields) => {
                let mut map = s.serialize_map(Some(fields.len()))?;
                for (k, v) in fields {
                    map.serialize_entry(k, v)?;
                }
                map.end()
            }
        }
    }
}

/// Return `value` as indented JSON with a final newline.
///
/// # Errors
/// [`CliError::Write`] if `value` cannot be serialized.
pub fn text(value: &impl Serialize) -> Result<String, CliError> {
    let mut text = serde_json::to_string_pretty(value).map_err(error)?;
    text.push('\n');
    Ok(text)
}

/// An object `{"<key>": <value>, "<array>": [rows…]}` written one row at a time.
#[derive(Debug)]
pub struct Rows {
    rows: usize,
}

impl Rows {
    /// Write the start of the object, with one `key: value` field before the array.
    ///
    /// # Errors
    /// [`CliError::Write`] if `out` fails.
    pub fn start(
        out: &mut (impl Write + ?Sized),
        key: &str,
        value: &impl Serialize,
        array: &str,
    ) -> Result<Rows, CliError> {
        let head = format!(
            "{{{}: {}, {}: [",
            serde_json::to_string(key).map_err(error)?,
            serde_json::to_string(value).map_err(error)?,
            serde_json::to_string(array).map_err(error)?
        );
        out.write_all(head.as_bytes()).map_err(|source| CliError::Write { path: None, source })?;
        Ok(Rows { rows: 0 })
    }

    /// Write one row (compact, on its own line).
    ///
    /// # Errors
    /// [`CliError::Write`] if `out` fails or `row` cannot be serialized.
    pub fn row(
        &mut self,
        out: &mut (impl Write + ?Sized),
        row: &impl Serialize,
    ) -> Result<(), CliError> {
        let sep: &[u8] = if self.rows == 0 { b"\n  " } else { b",\n  " };
        self.rows += 1;
        out.write_all(sep).map_err(|source| CliError::Write { path: None, source })?;
        serde_json::to_writer(&mut *out, row).map_err(error)
    }

    /// Write the end of the object.
    ///
    /// # Errors
    /// [`CliError::Write`] if `out` fails.
    pub fn finish(self, out: &mut (impl Write + ?Sized)) -> Result<(), CliError> {
        let end: &[u8] = if self.rows == 0 { b"]}\n" } else { b"\n]}\n" };
        out.write_all(end).map_err(|source| CliError::Write { path: None, source })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hand_built_values_keep_their_key_order() {
        let v = Json::Obj(vec![
            ("z".into(), Json::Num(0.1)),
            ("a".into(), Json::strs(["x"])),
            ("n".into(), Json::Num(f64::NAN)),
        ]);
        let text = v.render();
        assert!(text.find("\"z\"").unwrap() < text.find("\"a\"").unwrap(), "{text}");
        let back: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(back["z"], 0.1);
        assert_eq!(back["a"][0], "x");
        assert!(back["n"].is_null());
    }

    #[test]
    fn rows_make_one_json_document() {
        let mut out = Vec::new();
        let mut rows = Rows::start(&mut out, "model", &"previous", "rows").unwrap();
        rows.row(&mut out, &serde_json::json!({"x": 0.1, "flags": ["a"]})).unwrap();
        rows.row(&mut out, &serde_json::json!({"x": f64::NAN})).unwrap();
        rows.finish(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let v: serde_json::Value = serde_json::from_str(&text).unwrap();
        assert_eq!(v["model"], "previous");
        assert_eq!(v["rows"][0]["x"], 0.1);
        assert!(v["rows"][1]["x"].is_null());
        assert_eq!(text.lines().count(), 4, "{text}");
        let mut out = Vec::new();
        Rows::start(&mut out, "model", &"m", "rows").unwrap().finish(&mut out).unwrap();
        assert_eq!(String::from_utf8(out).unwrap(), "{\"model\": \"m\", \"rows\": []}\n");
    }
}
