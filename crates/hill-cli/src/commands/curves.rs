//! `hill curves`: the element characteristics as CSV or SVG (the paper's Figs. 2–4):
//! force–length (Eq. 2), force–velocity on both branches (Eq. 3–11), PEE (Eq. 12),
//! SEE (Eq. 14) and the SDE damping coefficient (Eq. 13), all evaluated by hill-core.

use std::io::Write;

use hill_core::force_velocity::{self, HillParameters};
use hill_core::{Allowed, HillError, Muscle};
use hill_core::{force_length, parallel_elastic, serial_damping, serial_elastic};

use crate::args::{Curve, CurvesArgs, MuscleChoice};
use crate::error::{CliError, finite};
use crate::render::svg::{self as plot, Line, Panel};
use crate::render::{csv as csv_out, emit, num};

const ALL: [Curve; 5] = [Curve::Fl, Curve::Fv, Curve::Pee, Curve::See, Curve::Sde];

/// Run `hill curves`.
///
/// # Errors
/// Bad parameters or options (`--q`, `--l-ce`), non-finite values, write errors.
pub fn run(args: &CurvesArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let s = super::load_scenario(args.params.as_deref())?;
    let p = match args.muscle {
        MuscleChoice::Flexor => s.flexor,
        MuscleChoice::Extensor => s.extensor,
    };
    if let Some(path) = &args.plot {
        plot::check_svg_path("--plot", path)?;
    }
    let m = p.validate()?;
    let q = HillError::check_input("q", args.q, Allowed::Closed(p.q_0, 1.0))?;
    let l_ce =
        HillError::check_input("l_CE", args.l_ce.unwrap_or(p.l_ce_opt), Allowed::Above(0.0))?;
    let ctx = Ctx { m: &m, q, l_ce, n: args.points as usize };
    let curves = args.curve.map_or(ALL.to_vec(), |c| vec![c]);
    let tables = curves.iter().map(|&c| ctx.table(c)).collect::<Result<Vec<_>, _>>()?;
    match &args.plot {
        Some(path) => {
            let panels: Vec<Panel> = tables.iter().map(CurveTable::panel).collect();
            let title = format!(
                "{} element curves (cf. Haeufle et al. 2014, Figs. 2–4)",
                args.muscle.name()
            );
            emit(Some(path), out, &plot::figure(&title, &panels, panels.len().min(2)))
        }
        None => emit(args.output.as_deref(), out, &tables[0].csv()?),
    }
}

/// One y column of a curve.
struct Column {
    name: &'static str,
    label: &'static str,
    color: &'static str,
    dashed: bool,
    plotted: bool,
    values: Vec<f64>,
}

/// A curve: x values and one or more y columns.
struct CurveTable {
    title: String,
    x_name: &'static str,
    x_label: &'static str,
    y_label: &'static str,
    x: Vec<f64>,
    columns: Vec<Column>,
}

impl CurveTable {
    fn csv(&self) -> Result<String, CliError> {
        let mut w = csv_out::writer(Vec::new());
        let names = std::iter::once(self.x_name).chain(self.columns.iter().map(|c| c.name));
        w.write_record(names).map_err(csv_out::error)?;
        for (i, x) in self.x.iter().enumerate() {
            let ys = self.columns.iter().map(|c| num(c.values[i]));
            w.write_record(std::iter::once(num(*x)).chain(ys)).map_err(csv_out::error)?;
        }
        csv_out::text(w)
    }

    fn panel(&self) -> Panel {
        let lines = self.columns.iter().filter(|c| c.plotted).map(|c| Line {
            label: c.label.into(),
            color: c.color,
            dashed: c.dashed,
            points: self.x.iter().copied().zip(c.values.iter().copied()).collect(),
        });
        Panel {
            title: self.title.clone(),
            x_label: self.x_label.into(),
            y_label: self.y_label.into(),
            lines: lines.collect(),
        }
    }
}

/// The muscle and the options the curves depend on.
struct Ctx<'a> {
    m: &'a Muscle,
    q: f64,
    l_ce: f64,
    n: usize,
}

fn column(
    name: &'static str,
    label: &'static str,
    color: &'static str,
    values: Vec<f64>,
) -> Column {
    Column { name, label, color, dashed: false, plotted: true, values }
}

impl Ctx<'_> {
    /// Return `n` evenly spaced values from `lo` to `hi`.
    fn span(&self, lo: f64, hi: f64) -> Vec<f64> {
        let last = (self.n - 1) as f64;
        (0..self.n).map(|i| lo + (hi - lo) * i as f64 / last).collect()
    }

    fn table(&self, curve: Curve) -> Result<CurveTable, CliError> {
        let t = match curve {
            Curve::Fl => self.force_length(),
            Curve::Fv => self.force_velocity(),
            Curve::Pee => self.pee(),
            Curve::See => self.see(),
            Curve::Sde => self.sde(),
        };
        for c in &t.columns {
            for (x, y) in t.x.iter().zip(&c.values) {
                finite(|| format!("{} at {} = {}", c.name, t.x_name, num(*x)), *y)?;
            }
        }
        Ok(t)
    }

    fn concentric(&self, l_ce: f64) -> (f64, HillParameters) {
        let f_isom = force_length::f_isom(self.m, l_ce);
        (f_isom, force_velocity::concentric(self.m, l_ce, f_isom, self.q))
    }

    fn force_length(&self) -> CurveTable {
        let opt = self.m.params().l_ce_opt;
        let x = self.span(0.5 * opt, 1.4 * opt);
        let f_isom: Vec<f64> = x.iter().map(|&l| force_length::f_isom(self.m, l)).collect();
        let f_ce = x.iter().map(|&l| {
            let (f, hill) = self.concentric(l);
            force_velocity::force(self.m, hill, f, self.q, 0.0)
        });
        let f_pee = x.iter().map(|&l| parallel_elastic::force(self.m, l)).collect();
        let mut isom = column("F_isom", "F_isom", plot::GREY, f_isom);
        isom.plotted = false;
        CurveTable {
            title: format!("Force–length, q = {} (Eq. 2, 12)", self.q),
            x_name: "l_CE",
            x_label: "l_CE (m)",
            y_label: "force (N)",
            columns: vec![
                isom,
                column("F_CE", "q F_isom F_max", plot::BLUE, f_ce.collect()),
                column("F_PEE", "F_PEE", plot::GREY, f_pee),
            ],
            x,
        }
    }

    fn force_velocity(&self) -> CurveTable {
        let (f_isom, conc) = self.concentric(self.l_ce);
        let ecc = force_velocity::eccentric(self.m, conc, f_isom, self.q);
        let scale = self.m.params().l_ce_opt * conc.b_rel;
        let v_max = scale * self.q * f_isom / conc.a_rel;
        let x = self.span(-v_max, 0.5 * scale);
        let force = |hill, v| force_velocity::force(self.m, hill, f_isom, self.q, v);
        let f2014 = x.iter().map(|&v| force(if v > 0.0 { ecc } else { conc }, v)).collect();
        let previous = x.iter().map(|&v| force(conc, v)).collect();
        let mut prev = column("F_CE_previous", "previous model", plot::RED, previous);
        prev.dashed = true;
        CurveTable {
            title: format!("Force–velocity, l_CE = {} m, q = {} (Eq. 3, 8)", self.l_ce, self.q),
            x_name: "dot_l_CE",
            x_label: "l̇_CE (m/s)",
            y_label: "F_CE (N)",
            columns: vec![column("F_CE_haeufle2014", "2014 model", plot::BLUE, f2014), prev],
            x,
        }
    }

    fn pee(&self) -> CurveTable {
        let p = self.m.params();
        let x = self.span((p.l_pee0_rel - 0.1) * p.l_ce_opt, (1.1 + p.delta_w_des) * p.l_ce_opt);
        let f = x.iter().map(|&l| parallel_elastic::force(self.m, l)).collect();
        CurveTable {
            title: "Parallel elastic element (Eq. 12)".into(),
            x_name: "l_CE",
            x_label: "l_CE (m)",
            y_label: "F_PEE (N)",
            columns: vec![column("F_PEE", "F_PEE", plot::BLUE, f)],
            x,
        }
    }

    fn see(&self) -> CurveTable {
        let p = self.m.params();
        let x = self
            .span(0.99 * p.l_see0, (1.0 + p.delta_u_see_nll + 2.0 * p.delta_u_see_l) * p.l_see0);
        let f = x.iter().map(|&l| serial_elastic::force(self.m, l)).collect();
        CurveTable {
            title: "Serial elastic element (Eq. 14)".into(),
            x_name: "l_SEE",
            x_label: "l_SEE (m)",
            y_label: "F_SEE (N)",
            columns: vec![column("F_SEE", "F_SEE", plot::BLUE, f)],
            x,
        }
    }

    /// The damping coefficient `d_SE` is the SDE force at unit relative velocity (Eq. 13),
    /// with `F_CE + F_PEE = F_MTC` (the force balance, Eq. 1).
    fn sde(&self) -> CurveTable {
        let x = self.span(0.0, self.m.params().f_max);
        let d = x.iter().map(|&f| serial_damping::force(self.m, f, 0.0, 1.0, 0.0)).collect();
        CurveTable {
            title: "Serial damping element (Eq. 13)".into(),
            x_name: "F_MTC",
            x_label: "F_MTC = F_CE + F_PEE (N)",
            y_label: "d_SE (N·s/m)",
            columns: vec![column("d_SE", "d_SE", plot::BLUE, d)],
            x,
        }
    }
}
