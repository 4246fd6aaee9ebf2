//! The site elbow (docs/reference/site-elbow.md) in rapier with Haeufle muscles.
//!
//! ```text
//! cargo run --release -p hill-rapier --example elbow -- [--a-e 0.2655] \
//!     [--model haeufle2014|previous] [--t-end 1] [--dt 1e-4] --csv
//! ```
//! With `--csv` it prints `t,phi_deg,omega_deg_s,flexor_f_mtc,extensor_f_mtc` rows (every
//! step); without, a summary and the wall-clock cost of the muscle part per step.

use std::process::ExitCode;
use std::time::Instant;

use hill_core::ModelVariant;
use hill_rapier::elbow::{Elbow, ElbowConfig};

const USAGE: &str =
    "usage: elbow [--a-e M] [--model haeufle2014|previous] [--t-end S] [--dt S] [--csv]";

fn parse() -> Result<(ElbowConfig, f64, bool), String> {
    let mut c = ElbowConfig::default();
    let (mut t_end, mut csv) = (1.0, false);
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        let mut value = |name: &str| -> Result<f64, String> {
            let v = args.next().ok_or(format!("{name} needs a value\n{USAGE}"))?;
            v.parse().map_err(|_| format!("{name} = {v:?} is not a number\n{USAGE}"))
        };
        match a.as_str() {
            "--a-e" => c.a_e = value("--a-e")?,
            "--t-end" => t_end = value("--t-end")?,
            "--dt" => c.dt = value("--dt")?,
            "--csv" => csv = true,
            "--model" => {
                let v = args.next().ok_or(format!("--model needs a value\n{USAGE}"))?;
                c.variant = ModelVariant::from_name(&v)
                    .ok_or(format!("--model = {v:?}: expected haeufle2014 or previous"))?;
            }
            "-h" | "--help" => return Err(USAGE.to_owned()),
            other => return Err(format!("unknown argument {other:?}\n{USAGE}")),
        }
    }
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(format!("invalid --t-end = {t_end}: must be > 0"));
    }
    Ok((c, t_end, csv))
}

/// The summary line: final angle, peak angular velocity and when φ first reached 130°
/// (`never` if it did not), as plain numbers.
fn summary(phi_end_deg: f64, omega_max_deg_s: f64, t_130: Option<f64>) -> String {
    let reach = t_130.map_or_else(|| "never".to_owned(), |t| format!("{t} s"));
    format!(
        "phi(t_end) = {phi_end_deg:.3} deg, omega_max = {omega_max_deg_s:.2} deg/s, \
         t(phi >= 130 deg) = {reach}"
    )
}

fn main() -> ExitCode {
    let (c, t_end, csv) = match parse() {
        Ok(p) => p,
        Err(e) => {
            eprintln!("{e}");
            return ExitCode::from(2);
        }
    };
    let mut elbow = match Elbow::new(&c) {
        Ok(e) => e,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let n = (t_end / c.dt).round() as u64;
    let mut out = String::new();
    let row = |out: &mut String, e: &Elbow| {
        let s = e.sample();
        out.push_str(&format!(
            "{},{},{},{},{}\n",
            s.t, s.phi_deg, s.omega_deg_s, s.flexor_f_mtc, s.extensor_f_mtc
        ));
    };
    if csv {
        out.push_str("t,phi_deg,omega_deg_s,flexor_f_mtc,extensor_f_mtc\n");
        row(&mut out, &elbow);
    }
    let (mut muscle_s, mut rapier_s) = (0.0, 0.0);
    let (mut omega_max, mut t_130) = (f64::NEG_INFINITY, None);
    for _ in 0..n {
        let t0 = Instant::now();
        let applied = elbow.muscles.apply_forces(&mut elbow.world.bodies);
        let t1 = Instant::now();
        elbow.world.step();
        let t2 = Instant::now();
        let advanced =
            applied.and_then(|()| elbow.muscles.advance(&elbow.world.bodies, c.dt, &elbow.q));
        let t3 = Instant::now();
        if let Err(e) = advanced {
            eprintln!("error at t = {} s: {e}", elbow.muscles.t());
            return ExitCode::FAILURE;
        }
        muscle_s += (t1 - t0 + (t3 - t2)).as_secs_f64();
        rapier_s += (t2 - t1).as_secs_f64();
        let s = elbow.sample();
        omega_max = omega_max.max(s.omega_deg_s);
        if t_130.is_none() && s.phi_deg >= 130.0 {
            t_130 = Some(s.t);
        }
        if csv {
            row(&mut out, &elbow);
        }
    }
    if csv {
        print!("{out}");
    } else {
        let s = elbow.sample();
        println!("model {}, a_e = {} m, dt = {} s, {n} steps", c.variant.name(), c.a_e, c.dt);
        println!("{}", summary(s.phi_deg, omega_max, t_130));
        println!(
            "per step: muscles {:.3} us, rapier {:.3} us",
            muscle_s / n as f64 * 1e6,
            rapier_s / n as f64 * 1e6
        );
    }
    ExitCode::SUCCESS
}

/// `cargo test -p hill-rapier --example elbow`.
#[cfg(test)]
mod tests {
    use super::summary;

    #[test]
    fn the_summary_prints_plain_numbers_or_never() {
        let reached = summary(134.98, 695.1, Some(0.1684));
        assert_eq!(
            reached,
            "phi(t_end) = 134.980 deg, omega_max = 695.10 deg/s, t(phi >= 130 deg) = 0.1684 s"
        );
        let missed = summary(90.0, 10.0, None);
        assert!(missed.ends_with("t(phi >= 130 deg) = never"), "{missed}");
        assert!(!reached.contains("Some") && !missed.contains("None"));
    }
}
