//! Hand-written SVG line charts: a figure of panels, each with axes, ticks at 1-2-5
//! steps, labels, dashed or solid lines and a legend placed where it hides least.

use std::fmt::Write as _;

/// Colour of the 2014 model (and of its flexor).
pub const BLUE: &str = "#1f4e9c";
/// Colour of the 2014 model's extensor.
pub const LIGHT_BLUE: &str = "#6fa8dc";
/// Colour of the previous model (and of its flexor).
pub const RED: &str = "#c62828";
/// Colour of the previous model's extensor.
pub const LIGHT_RED: &str = "#ef8a80";
/// Colour of reference lines.
pub const GREY: &str = "#777777";

const PANEL_W: f64 = 640.0;
const PANEL_H: f64 = 240.0;
const LEFT: f64 = 78.0;
const RIGHT: f64 = 18.0;
const TOP: f64 = 30.0;
const BOTTOM: f64 = 46.0;
const TITLE_H: f64 = 34.0;

/// One polyline of a panel.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Legend entry.
    pub label: String,
    /// Stroke colour.
    pub color: &'static str,
    /// Dashed instead of solid.
    pub dashed: bool,
    /// Data points `(x, y)`.
    pub points: Vec<(f64, f64)>,
}

/// One chart: axes with labels and the lines drawn in it.
#[derive(Debug, Clone, PartialEq)]
pub struct Panel {
    /// Title above the chart.
    pub title: String,
    /// Label of the x axis.
    pub x_label: String,
    /// Label of the y axis.
    pub y_label: String,
    /// The lines.
    pub lines: Vec<Line>,
}

/// Check that the plot file `path` (of option `option`) ends in `.svg`, the only format
/// written.
///
/// # Errors
/// [`CliError::Usage`](crate::error::CliError::Usage) naming the option, the path and the
/// allowed extension.
pub fn check_svg_path(option: &str, path: &std::path::Path) -> Result<(), crate::error::CliError> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    if ext.as_deref() == Some("svg") {
        return Ok(());
    }
    Err(crate::error::CliError::Usage(format!(
        "{option} {}: the plot is written as SVG, so the file name must end in .svg",
        path.display()
    )))
}

/// Return an SVG document with `panels` in a grid of `columns` columns under `title`.
pub fn figure(title: &str, panels: &[Panel], columns: usize) -> String {
    let columns = columns.max(1);
    let rows = panels.len().div_ceil(columns);
    let (w, h) = (PANEL_W * columns as f64, TITLE_H + PANEL_H * rows as f64);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" \
         viewBox=\"0 0 {w} {h}\" font-family=\"Helvetica, Arial, sans-serif\" font-size=\"12\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    text(&mut s, w / 2.0, 22.0, "middle", 15.0, title, "");
    for (i, p) in panels.iter().enumerate() {
        let (x0, y0) = (PANEL_W * (i % columns) as f64, TITLE_H + PANEL_H * (i / columns) as f64);
        panel(&mut s, i, p, x0, y0);
    }
    s.push_str("</svg>\n");
    s
}

/// Map data coordinates to the pixel box of one panel.
struct Frame {
    x: (f64, f64),
    y: (f64, f64),
    px: (f64, f64),
    py: (f64, f64),
}

impl Frame {
    fn at(&self, x: f64, y: f64) -> (f64, f64) {
        let fx = (x - self.x.0) / (self.x.1 - self.x.0);
        let fy = (y - self.y.0) / (self.y.1 - self.y.0);
        (self.px.0 + fx * (self.px.1 - self.px.0), self.py.1 - fy * (self.py.1 - self.py.0))
    }
}

fn panel(s: &mut String, index: usize, p: &Panel, x0: f64, y0: f64) {
    let pts = || {
        p.lines.iter().flat_map(|l| l.points.iter()).filter(|(x, y)| x.is_finite() && y.is_finite())
    };
    let x = padded(range(pts().map(|q| q.0)), 0.0);
    let yr = padded(range(pts().map(|q| q.1)), 0.0);
    let (ystep, _) = ticks(yr);
    let y = ((yr.0 / ystep + 1e-9).floor() * ystep, (yr.1 / ystep - 1e-9).ceil() * ystep);
    let f = Frame {
        x,
        y: padded(y, 0.03),
        px: (x0 + LEFT, x0 + PANEL_W - RIGHT),
        py: (y0 + TOP, y0 + PANEL_H - BOTTOM),
    };
    axes(s, index, p, &f);
    let _ = writeln!(s, "<g clip-path=\"url(#clip{index})\" fill=\"none\" stroke-width=\"1.6\">");
    for l in &p.lines {
        polyline(s, l, &f);
    }
    s.push_str("</g>\n");
    legend(s, &p.lines, &f);
}

fn axes(s: &mut String, index: usize, p: &Panel, f: &Frame) {
    let (l, r, t, b) = (f.px.0, f.px.1, f.py.0, f.py.1);
    let _ = writeln!(
        s,
        "<clipPath id=\"clip{index}\"><rect x=\"{l}\" y=\"{t}\" width=\"{}\" height=\"{}\"/></clipPath>",
        r - l,
        b - t
    );
    let _ = writeln!(
        s,
        "<rect x=\"{l}\" y=\"{t}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"black\"/>",
        r - l,
        b - t
    );
    let (xstep, xt) = ticks(f.x);
    for v in xt {
        let (px, _) = f.at(v, f.y.0);
        tick_line(s, px, b, px, b + 5.0);
        text(s, px, b + 18.0, "middle", 11.0, &tick_label(v, xstep), "");
    }
    let (ystep, yt) = ticks(f.y);
    for v in yt {
        let (_, py) = f.at(f.x.0, v);
        tick_line(s, l - 5.0, py, l, py);
        let _ = writeln!(
            s,
            "<line x1=\"{l}\" y1=\"{py:.2}\" x2=\"{r}\" y2=\"{py:.2}\" stroke=\"#e4e4e4\"/>"
        );
        text(s, l - 8.0, py + 4.0, "end", 11.0, &tick_label(v, ystep), "");
    }
    text(s, (l + r) / 2.0, t - 9.0, "middle", 13.0, &p.title, "font-weight=\"bold\"");
    text(s, (l + r) / 2.0, b + 36.0, "middle", 12.0, &p.x_label, "");
    let (cx, cy) = (l - 58.0, (t + b) / 2.0);
    let rot = format!("transform=\"rotate(-90 {cx:.2} {cy:.2})\"");
    text(s, cx, cy, "middle", 12.0, &p.y_label, &rot);
}

fn tick_line(s: &mut String, x1: f64, y1: f64, x2: f64, y2: f64) {
    let _ = writeln!(
        s,
        "<line x1=\"{x1:.2}\" y1=\"{y1:.2}\" x2=\"{x2:.2}\" y2=\"{y2:.2}\" stroke=\"black\"/>"
    );
}

fn polyline(s: &mut String, l: &Line, f: &Frame) {
    let mut d = String::new();
    for (i, &(x, y)) in l.points.iter().filter(|(x, y)| x.is_finite() && y.is_finite()).enumerate()
    {
        let (px, py) = f.at(x, y);
        let _ = write!(d, "{}{px:.2},{py:.2}", if i == 0 { "M" } else { " L" });
    }
    let dash = if l.dashed { " stroke-dasharray=\"7 4\"" } else { "" };
    let _ = writeln!(s, "<path d=\"{d}\" stroke=\"{}\"{dash}/>", l.color);
}

fn legend(s: &mut String, lines: &[Line], f: &Frame) {
    let labelled: Vec<&Line> = lines.iter().filter(|l| !l.label.is_empty()).collect();
    if labelled.is_empty() {
        return;
    }
    let chars = labelled.iter().map(|l| l.label.chars().count()).max().unwrap_or(0);
    let (w, h) = (40.0 + 6.5 * chars as f64, 8.0 + 16.0 * labelled.len() as f64);
    let (x, y) = legend_corner(lines, f, w, h);
    let _ = writeln!(
        s,
        "<rect x=\"{x:.2}\" y=\"{y:.2}\" width=\"{w:.2}\" height=\"{h:.2}\" fill=\"white\" \
         fill-opacity=\"0.85\" stroke=\"#999999\"/>"
    );
    for (i, l) in labelled.iter().enumerate() {
        let ly = y + 12.0 + 16.0 * i as f64;
        let dash = if l.dashed { " stroke-dasharray=\"7 4\"" } else { "" };
        let _ = writeln!(
            s,
            "<line x1=\"{:.2}\" y1=\"{ly:.2}\" x2=\"{:.2}\" y2=\"{ly:.2}\" stroke=\"{}\" stroke-width=\"1.6\"{dash}/>",
            x + 6.0,
            x + 30.0,
            l.color
        );
        text(s, x + 36.0, ly + 4.0, "start", 11.0, &l.label, "");
    }
}

/// Return the top-left pixel of the legend box: the inner corner covering fewest data points.
fn legend_corner(lines: &[Line], f: &Frame, w: f64, h: f64) -> (f64, f64) {
    let (l, r, t, b) = (f.px.0 + 6.0, f.px.1 - w - 6.0, f.py.0 + 6.0, f.py.1 - h - 6.0);
    let covered = |(x, y): (f64, f64)| {
        let pts = lines.iter().flat_map(|line| line.points.iter());
        pts.map(|&(px, py)| f.at(px, py))
            .filter(|&(px, py)| (x..=x + w).contains(&px) && (y..=y + h).contains(&py))
            .count()
    };
    [(r, t), (l, t), (r, b), (l, b)].into_iter().min_by_key(|&c| covered(c)).unwrap_or((r, t))
}

fn text(s: &mut String, x: f64, y: f64, anchor: &str, size: f64, body: &str, extra: &str) {
    let _ = writeln!(
        s,
        "<text x=\"{x:.2}\" y=\"{y:.2}\" text-anchor=\"{anchor}\" font-size=\"{size}\" {extra}>{}</text>",
        escape(body)
    );
}

fn escape(t: &str) -> String {
    t.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

/// Return `(min, max)` of `values`, `(0, 1)` when there are none.
fn range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if lo.is_finite() { (lo, hi) } else { (0.0, 1.0) }
}

/// Widen `(lo, hi)` by `fraction` of its width on both sides; a point becomes an interval.
fn padded((lo, hi): (f64, f64), fraction: f64) -> (f64, f64) {
    if hi > lo {
        let pad = (hi - lo) * fraction;
        (lo - pad, hi + pad)
    } else {
        let pad = if lo == 0.0 { 1.0 } else { lo.abs() * 0.1 };
        (lo - pad, hi + pad)
    }
}

/// Return a 1–2–5 tick step for `(lo, hi)` and the ticks inside it.
pub fn ticks((lo, hi): (f64, f64)) -> (f64, Vec<f64>) {
    let raw = (hi - lo) / 6.0;
    let mag = 10f64.powf(raw.log10().floor());
    let step = [1.0, 2.0, 5.0, 10.0]
        .into_iter()
        .map(|m| m * mag)
        .find(|&s| s >= raw)
        .unwrap_or(10.0 * mag);
    let first = (lo / step - 1e-9).ceil() as i64;
    let last = (hi / step + 1e-9).floor() as i64;
    (step, (first..=last).map(|k| k as f64 * step).collect())
}

fn tick_label(v: f64, step: f64) -> String {
    let decimals = (-step.log10().floor()).max(0.0) as usize;
    let s = format!("{v:.decimals$}");
    if s.trim_start_matches('-').chars().all(|c| c == '0' || c == '.') {
        s.trim_start_matches('-').to_owned()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ticks_are_round_numbers_inside_the_range() {
        let (step, t) = ticks((0.0, 1.0));
        assert_eq!(step, 0.2);
        assert_eq!(t.len(), 6);
        let (step, t) = ticks((-3.0, 1420.0));
        assert_eq!(step, 500.0);
        assert_eq!(t, vec![0.0, 500.0, 1000.0]);
        assert_eq!(tick_label(-0.0, 0.2), "0.0");
        assert_eq!(tick_label(1000.0, 500.0), "1000");
    }

    #[test]
    fn figure_has_a_path_per_line_and_legend_entries() {
        let line = |label: &str, dashed| Line {
            label: label.into(),
            color: BLUE,
            dashed,
            points: vec![(0.0, 1.0), (1.0, 2.0), (2.0, f64::NAN)],
        };
        let p = Panel {
            title: "t".into(),
            x_label: "x".into(),
            y_label: "y <1>".into(),
            lines: vec![line("a", false), line("b", true)],
        };
        let svg = figure("T & T", &[p.clone(), p], 1);
        assert_eq!(svg.matches("<path ").count(), 4);
        assert!(svg.contains("T &amp; T") && svg.contains("y &lt;1&gt;"));
        assert!(!svg.contains("NaN"));
        assert!(svg.starts_with("<svg") && svg.ends_with("</svg>\n"));
    }
}
