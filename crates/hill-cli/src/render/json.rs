//! A small JSON writer: [`Json`] values keep their object key order and are rendered
//! with two-space indentation, containers of scalars on one line, numbers exact
//! (shortest round-trip digits, [`num`]) and non-finite numbers as `null`.

use super::num;

/// A JSON value; objects keep their key order.
#[derive(Debug, Clone, PartialEq)]
pub enum Json {
    /// `null`.
    Null,
    /// An integer.
    Int(u64),
    /// A finite number (written with [`num`]).
    Num(f64),
    /// A string.
    Str(String),
    /// An array.
    Arr(Vec<Json>),
    /// An object.
    Obj(Vec<(String, Json)>),
}

impl Json {
    /// Convert a summary metric (`null` when missing).
    pub fn metric(m: hill_core::arm::Metric) -> Json {
        match m {
            hill_core::arm::Metric::Real(x) => Json::Num(x),
            hill_core::arm::Metric::Missing => Json::Null,
            hill_core::arm::Metric::Count(n) => Json::Int(n),
            hill_core::arm::Metric::Flags(f) => Json::strs(f.names()),
        }
    }

    /// Build an array of numbers.
    pub fn nums(xs: impl IntoIterator<Item = f64>) -> Json {
        Json::Arr(xs.into_iter().map(Json::Num).collect())
    }

    /// Build an array of strings.
    pub fn strs<S: Into<String>>(xs: impl IntoIterator<Item = S>) -> Json {
        Json::Arr(xs.into_iter().map(|s| Json::Str(s.into())).collect())
    }

    /// Return the value indented with two spaces, containers of scalars on one line (and
    /// objects whose values are scalars or short arrays of scalars).
    pub fn render(&self) -> String {
        let mut s = String::new();
        self.write(&mut s, 0);
        s.push('\n');
        s
    }

    fn is_scalar(&self) -> bool {
        !matches!(self, Json::Arr(_) | Json::Obj(_))
    }

    /// A scalar or a short array of scalars (e.g. a list of flag names): an object of
    /// these is still written on one line (one line per sweep run).
    fn is_inline(&self) -> bool {
        match self {
            Json::Arr(items) => items.len() <= 8 && items.iter().all(Json::is_scalar),
            other => other.is_scalar(),
        }
    }

    fn write(&self, s: &mut String, indent: usize) {
        match self {
            Json::Null => s.push_str("null"),
            Json::Int(i) => s.push_str(&i.to_string()),
            Json::Num(x) if x.is_finite() => s.push_str(&num(*x)),
            Json::Num(_) => s.push_str("null"),
            Json::Str(t) => quote(s, t),
            Json::Arr(items) => {
                let one_line = items.iter().all(Json::is_scalar);
                container(s, indent, ('[', ']'), one_line, items.iter().map(|v| (None, v)));
            }
            Json::Obj(fields) => {
                let one_line = fields.iter().all(|(_, v)| v.is_inline());
                let entries = fields.iter().map(|(k, v)| (Some(k.as_str()), v));
                container(s, indent, ('{', '}'), one_line, entries);
            }
        }
    }
}

fn container<'a>(
    s: &mut String,
    indent: usize,
    (open, close): (char, char),
    one_line: bool,
    entries: impl ExactSizeIterator<Item = (Option<&'a str>, &'a Json)>,
) {
    let empty = entries.len() == 0;
    s.push(open);
    let pad = " ".repeat(indent + 2);
    for (i, (key, value)) in entries.enumerate() {
        if i > 0 {
            s.push(',');
        }
        if one_line {
            if i > 0 {
                s.push(' ');
            }
        } else {
            s.push('\n');
            s.push_str(&pad);
        }
        if let Some(k) = key {
            quote(s, k);
            s.push_str(": ");
        }
        value.write(s, indent + 2);
    }
    if !one_line && !empty {
        s.push('\n');
        s.push_str(&" ".repeat(indent));
    }
    s.push(close);
}

fn quote(s: &mut String, t: &str) {
    s.push('"');
    for c in t.chars() {
        match c {
            '"' => s.push_str("\\\""),
            '\\' => s.push_str("\\\\"),
            '\n' => s.push_str("\\n"),
            c if (c as u32) < 0x20 => s.push_str(&format!("\\u{:04x}", c as u32)),
            c => s.push(c),
        }
    }
    s.push('"');
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn json_layout_and_escaping() {
        let v = Json::Obj(vec![
            ("a".into(), Json::nums([1.0, 0.5])),
            ("b".into(), Json::Obj(vec![("c\"".into(), Json::Null)])),
            ("d".into(), Json::Arr(vec![])),
        ]);
        assert_eq!(
            v.render(),
            "{\n  \"a\": [1, 0.5],\n  \"b\": {\"c\\\"\": null},\n  \"d\": []\n}\n"
        );
    }
}
