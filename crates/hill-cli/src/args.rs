//! The command line (clap derive): one `Args` struct per subcommand with its options,
//! value enums for models, formats, muscles and curves; no behaviour.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use hill_core::arm::Geometry;
use hill_core::{ActivationModel, ModelVariant};

/// The Haeufle et al. (2014) Hill-type muscle model: arm scenario, MTC evaluation,
/// element curves and parameter files.
///
/// Errors go to stderr as `error: …`; exit code 2 for bad input (arguments, parameter
/// files, CSV rows, parameter values), 1 when a simulation or evaluation fails.
#[derive(Debug, Parser)]
#[command(name = "hill", version)]
pub struct Cli {
    /// What to do.
    #[command(subcommand)]
    pub command: Command,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// Simulate the elbow-arm scenario (paper, section 3) and compare with the paper's figures.
    Arm(ArmArgs),
    /// Evaluate the MTC model for every state of a CSV file.
    ///
    /// Input columns (header line, any order): l_CE, l_MTC, dot_l_MTC, q (SI units) and
    /// optionally muscle (flexor or extensor, default flexor). The output repeats the input
    /// columns and adds F_MTC, dot_l_CE, F_SEE, F_PEE, F_isom, F_CE, F_SDE, branch
    /// (concentric/eccentric) and flags (corner cases joined by `|`, empty if none).
    /// Blank lines and lines starting with `#` are skipped.
    Eval(EvalArgs),
    /// Run the arm scenario once per parameter set of a grid file, in parallel.
    ///
    /// The grid is a TOML file of axes (the runs are their cartesian product) or a CSV file
    /// of rows (one run each); the output has one row per run. `hill sweep --help` describes
    /// both formats and the output columns.
    #[command(long_about = SWEEP_HELP)]
    Sweep(SweepArgs),
    /// Write an element curve as CSV, or plot the curves as SVG.
    Curves(CurvesArgs),
    /// Print the initial CE length l_CE (m) of the static equilibrium at l_MTC and q.
    Equilibrium(EquilibriumArgs),
    /// Print the parameter file that --params reads (every key, with defaults).
    ///
    /// Every section and key is optional in a file; missing ones keep their defaults.
    /// With --preset, only that muscle's section of the 2014 parameter set is printed.
    Params(ParamsArgs),
    /// Drive one muscle with sampled l_MTC(t) (or a joint angle) and stimulation u(t).
    ///
    /// The input is a CSV file (plain or gzip) with a header line; the inputs are linearly
    /// interpolated between samples, u is saturated to [q_0, 1], a(0) = u(0) and l_CE(0) is
    /// the static equilibrium. Integrated sample interval by sample interval with DOPRI5.
    /// The output has one row per output time with the element forces and powers, the
    /// activation and the metabolic energy (columns named with their units: t_s,
    /// energy_J_kg, f_mtc_N, p_ce_W, …).
    Drive(DriveArgs),
    /// Run the plantarflexion experiment of Haeufle et al. (2020) on the shipped data.
    ///
    /// The gastrocnemius medialis of the plantarflexion reference
    /// (docs/reference/plantarflexion.md) driven for 60 s by the measured ankle angle and EMG,
    /// compared with the ³¹P-MRS energies (raw and relative to 1.96 s).
    Plantarflexion(PlantarflexionArgs),
}

/// The long help of `hill sweep`.
const SWEEP_HELP: &str = "\
Run the arm scenario once per parameter set of a grid file, in parallel.

The grid (--grid) is a TOML or CSV file of parameter names and values:

  grid.toml: one axis (a list of values, or a single value) per parameter; the runs
  are the cartesian product in file order, the last axis varying fastest:

    q_flex = [0.5, 0.66]           # arm names: I, q_flex, t_end, \"flex_lmtc[0]\", ...
    \"extensor.F_max\" = 1420        # a muscle parameter as a quoted dotted key
    [flexor]                       # or in a [flexor] / [extensor] / [arm] table
    F_max = [1300, 1420]

  grid.csv: a header line of parameter names, then one line of values per run
  (blank lines and lines starting with `#` are skipped):

    q_flex,flexor.F_max
    0.5,1300

Each run starts from the default scenario (or --params) and sets its values. The
output has one row per run, in grid order: the parameter columns, then model,
t_reach_s (empty / null if the target is never reached), omega_max_deg_s,
t_omega_max_s, phi_max_deg, phi_end_deg, rhs_evals, steps_accepted, steps_rejected,
stage_retries, flexor_flags and extensor_flags (the flags met by any muscle evaluation
of the run, names joined by `|`; lists of names in JSON) and error. A run that fails (e.g. an invalid value) has empty metrics and its message
in `error`; the other runs are unaffected and the exit code stays 0. A bad grid file
(unknown parameter name, ragged or non-numeric row, no runs) exits 2.

A progress bar appears on stderr (a terminal only) when a sweep takes over a second.";

/// Options of `hill arm`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct ArmArgs {
    /// Which model(s) to simulate.
    #[arg(long, value_enum, default_value_t = ModelChoice::Both)]
    pub model: ModelChoice,
    /// Output format.
    #[arg(long, value_enum, default_value_t = ArmFormat::Table)]
    pub format: ArmFormat,
    /// Write the output to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Include the time series: JSON adds a "series" object per run; CSV writes one row
    /// per sample instead of the summaries (not with --format table).
    #[arg(long)]
    pub series: bool,
    /// Sample the series every DT seconds (dense output) instead of at every accepted step.
    #[arg(long, value_name = "DT")]
    pub dt: Option<f64>,
    /// Also write a plot of angle, angular velocity and MTC forces (like Fig. 5) as SVG.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Parameter file (see `hill params`); the options below override it.
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value = "1e-6")]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value = "1e-9")]
    pub atol: f64,
    /// Also report each muscle's element work over the run (J): a block after the table,
    /// extra summary columns in CSV, extra fields per run in JSON, each prefixed
    /// flexor_ / extensor_: w_ce_J (CE work, ∫ −F_CE·dl_CE/dt), w_mtc_J (work on the arm,
    /// ∫ −F_MTC·dl_MTC/dt), d_sde_J (dissipated in the serial damper, ≥ 0), de_see_J and
    /// de_pee_J (change of the stored elastic energies) and residual_J
    /// (w_ce − w_mtc − de_see − de_pee − d_sde, zero up to the integration error). Not
    /// with --series --format csv.
    #[arg(long)]
    pub work: bool,
    /// Simulated time (s); default t_end of the parameters (1.0).
    #[arg(long, value_name = "SECONDS")]
    pub t_end: Option<f64>,
    /// Activation dynamics; default activation of the parameters (none).
    #[arg(long, value_enum)]
    pub activation: Option<Activation>,
    /// Muscle paths; default geometry of the parameters (polynomials).
    #[arg(long, value_enum)]
    pub geometry: Option<GeometryChoice>,
    /// Extensor origin behind the hinge for --geometry sites (m); default a_e of the
    /// parameters (0.2655).
    #[arg(long, value_name = "M")]
    pub a_e: Option<f64>,
}

/// Options of `hill drive`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct DriveArgs {
    /// Input CSV file (plain or .gz) of the sampled signals.
    #[arg(long, short, value_name = "FILE")]
    pub input: PathBuf,
    /// Column of the sample times (s).
    #[arg(long, default_value = "t")]
    pub time_column: String,
    /// Column of the MTC length (m) (unless --angle-column is given).
    #[arg(long, default_value = "l_mtc")]
    pub l_mtc_column: String,
    /// Column of the stimulation u (1).
    #[arg(long, default_value = "u")]
    pub u_column: String,
    /// Column of a joint angle (deg) instead of l_MTC: l_MTC = l_mtc_ref + lever_arm · angle (rad).
    #[arg(long, requires_all = ["lever_arm", "l_mtc_ref"])]
    pub angle_column: Option<String>,
    /// Lever arm (m) for --angle-column (negative when a larger angle shortens the MTC).
    #[arg(long, value_name = "M")]
    pub lever_arm: Option<f64>,
    /// Reference MTC length (m) at angle 0, for --angle-column.
    #[arg(long, value_name = "M")]
    pub l_mtc_ref: Option<f64>,
    /// Metabolic energy model.
    #[arg(long, value_enum, default_value_t = EnergyChoice::Haeufle2020)]
    pub energy: EnergyChoice,
    /// Activation dynamics.
    #[arg(long, value_enum, default_value_t = DriveActivation::Umberger)]
    pub activation: DriveActivation,
    /// First-order activation time constant (s).
    #[arg(long, default_value = "0.01")]
    pub tau_act: f64,
    /// Muscle parameter file: `[muscle]` (the keys of `hill params --preset flexor`) and
    /// `[energy]` (model, FT, rho, tension, v_max_ST, h_AM, S, alpha_ST, alpha_FT, alpha_L,
    /// f_FT, mass); default: the GM of the plantarflexion experiment.
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Model variant.
    #[arg(long, value_enum, default_value_t = Variant::Haeufle2014)]
    pub model: Variant,
    /// Output format.
    #[arg(long, value_enum, default_value_t = DataFormat::Csv)]
    pub format: DataFormat,
    /// Write the output to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Output spacing (s), rounded to a whole number of input samples; default every sample.
    #[arg(long, value_name = "DT")]
    pub dt: Option<f64>,
    /// Integrator tolerances.
    #[command(flatten)]
    pub tol: ToleranceArgs,
}

/// Options of `hill plantarflexion`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct PlantarflexionArgs {
    /// Metabolic energy model.
    #[arg(long, value_enum, default_value_t = PlantarflexionEnergy::Haeufle2020)]
    pub energy: PlantarflexionEnergy,
    /// Output format: the comparison table, or the time series (every 10 ms) as CSV/JSON.
    #[arg(long, value_enum, default_value_t = ArmFormat::Table)]
    pub format: ArmFormat,
    /// Write the output to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Also plot E(t) with the measurements (±10 % bars) and a(t), F_MTC(t) as SVG.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Integrator tolerances.
    #[command(flatten)]
    pub tol: ToleranceArgs,
}

/// The integrator's tolerances (every state component).
#[derive(Debug, Clone, Copy, Args)]
pub struct ToleranceArgs {
    /// Relative tolerance of the integrator.
    #[arg(long, default_value = "1e-6")]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value = "1e-9")]
    pub atol: f64,
}

/// Options of `hill eval`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct EvalArgs {
    /// Input CSV file; stdin if absent or `-` (at a terminal, a notice on stderr says how
    /// to end the input).
    #[arg(long, short, value_name = "FILE")]
    pub input: Option<PathBuf>,
    /// Model variant.
    #[arg(long, value_enum, default_value_t = Variant::Haeufle2014)]
    pub model: Variant,
    /// Parameter file (see `hill params`).
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = DataFormat::Csv)]
    pub format: DataFormat,
    /// Write the output to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Evaluate on N threads (the output is identical for every N).
    #[arg(long, value_name = "N", default_value_t = 1, value_parser = clap::value_parser!(u32).range(1..=MAX_THREADS))]
    pub threads: u32,
    /// Compute and write only these output columns, comma-separated, in this order
    /// (default: F_MTC,dot_l_CE,F_SEE,F_PEE,F_isom,F_CE,F_SDE,branch,flags).
    #[arg(long, value_name = "NAMES", value_delimiter = ',')]
    pub outputs: Option<Vec<String>>,

    /// Add the exact partial derivatives: columns d_OUT/d_IN for OUT in dot_l_CE, F_MTC,
    /// F_SEE, F_CE and IN in l_CE, l_MTC, dot_l_MTC, q, then kinks (non-smooth points where
    /// the partials are one-sided).
    #[arg(long)]
    pub jacobian: bool,
}

/// Most threads `--threads` accepts.
pub const MAX_THREADS: i64 = 1024;

/// Options of `hill sweep`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct SweepArgs {
    /// The grid: FILE.toml (axes, cartesian product) or FILE.csv (one row per run).
    #[arg(long, value_name = "FILE")]
    pub grid: PathBuf,
    /// Which model(s) to simulate for each run (`both`: one row per model, 2014 model
    /// first); a CSV grid's `model` column overrides it for its row.
    #[arg(long, value_enum, default_value_t = ModelChoice::Haeufle2014)]
    pub model: ModelChoice,
    /// Run on N threads; default: the available parallelism. The output is identical for
    /// every N.
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u32).range(1..=MAX_THREADS))]
    pub threads: Option<u32>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = DataFormat::Csv)]
    pub format: DataFormat,
    /// Write the output to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE")]
    pub output: Option<PathBuf>,
    /// Parameter file of the base scenario (see `hill params`); the grid's values override it.
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value = "1e-6")]
    pub rtol: f64,
    /// Absolute tolerance of the integrator.
    #[arg(long, default_value = "1e-9")]
    pub atol: f64,
}

/// Options of `hill curves`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct CurvesArgs {
    /// The curve to write as CSV (required unless --plot; with --plot, only this curve).
    #[arg(long, value_enum, required_unless_present = "plot")]
    pub curve: Option<Curve>,
    /// The muscle.
    #[arg(long, value_enum, default_value_t = MuscleChoice::Flexor)]
    pub muscle: MuscleChoice,
    /// Activity q for the force–length (q F_isom F_max) and force–velocity curves.
    #[arg(long, default_value_t = 1.0)]
    pub q: f64,
    /// CE length (m) of the force–velocity curve; default l_CE,opt.
    #[arg(long, value_name = "METRES")]
    pub l_ce: Option<f64>,
    /// Number of points per curve (at least 2).
    #[arg(long, default_value_t = 201, value_parser = clap::value_parser!(u32).range(2..=1_000_000))]
    pub points: u32,
    /// Parameter file (see `hill params`).
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
    /// Write an SVG plot to FILE instead of CSV: all curves (like Figs. 2–4), or --curve only.
    #[arg(long, value_name = "FILE.svg")]
    pub plot: Option<PathBuf>,
    /// Write the CSV to FILE instead of stdout.
    #[arg(long, short, value_name = "FILE", conflicts_with = "plot")]
    pub output: Option<PathBuf>,
}

/// Options of `hill equilibrium`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct EquilibriumArgs {
    /// MTC length l_MTC (m).
    #[arg(long, value_name = "METRES")]
    pub l_mtc: f64,
    /// Activity q.
    #[arg(long)]
    pub q: f64,
    /// The muscle.
    #[arg(long, value_enum, default_value_t = MuscleChoice::Flexor)]
    pub muscle: MuscleChoice,
    /// Parameter file (see `hill params`).
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
}

/// Options of `hill params`.
#[derive(Debug, Args)]
pub struct ParamsArgs {
    /// Print only this muscle's section, with the 2014 parameter set.
    #[arg(long, value_enum, conflicts_with = "params")]
    pub preset: Option<MuscleChoice>,
    /// Print the complete file with this parameter file applied (normalised, validated).
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,
}

/// Which models `hill arm` simulates.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ModelChoice {
    /// Haeufle et al. (2014): concentric and eccentric force–velocity relation.
    Haeufle2014,
    /// The previous model (Günther et al. 2007): the concentric hyperbola for every velocity.
    Previous,
    /// Both, 2014 model first.
    Both,
}

impl ModelChoice {
    /// Return the model variants, in output order.
    pub fn variants(self) -> &'static [ModelVariant] {
        match self {
            ModelChoice::Haeufle2014 => &[ModelVariant::Haeufle2014],
            ModelChoice::Previous => &[ModelVariant::Previous],
            ModelChoice::Both => &ModelVariant::ALL,
        }
    }
}

/// One model variant.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Variant {
    /// Haeufle et al. (2014): concentric and eccentric force–velocity relation.
    Haeufle2014,
    /// The previous model (Günther et al. 2007): the concentric hyperbola for every velocity.
    Previous,
}

impl From<Variant> for ModelVariant {
    fn from(v: Variant) -> Self {
        match v {
            Variant::Haeufle2014 => ModelVariant::Haeufle2014,
            Variant::Previous => ModelVariant::Previous,
        }
    }
}

/// Output format of `hill arm`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ArmFormat {
    /// Aligned table of the summaries next to the paper's figures.
    Table,
    /// Comma-separated values, numbers with every digit.
    Csv,
    /// JSON object {"runs": [...]}, numbers with every digit.
    Json,
}

/// Output format of `hill eval`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DataFormat {
    /// Comma-separated values, numbers with every digit.
    Csv,
    /// JSON object {"model": ..., "rows": [...]} ("runs" for sweep), numbers with every digit.
    Json,
}

/// Activation dynamics of the arm scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Activation {
    /// None: q_flex, q_ext are the activities.
    None,
    /// First order, q' = (u − q)/tau_act.
    FirstOrder,
    /// Hatze (1977), length dependent.
    Hatze,
    /// Umberger/He: a' = (u − a)(c₁ u + c₂), constants umberger_c1, umberger_c2.
    Umberger,
    /// MuJoCo's muscle activation (Millard et al. 2013): first order, time constant
    /// tau_act (0.5 + 1.5 a) rising and tau_deact / (0.5 + 1.5 a) falling.
    Millard,
}

/// Metabolic energy model of `hill drive`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum EnergyChoice {
    /// The authors' Simulink model of Haeufle et al. (2020), unit conventions included.
    Haeufle2020,
    /// The same heat terms in the units of Umberger et al. (2003).
    Umberger2003,
    /// No heat model (the element works are still integrated).
    None,
}

/// Metabolic energy model of `hill plantarflexion`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum PlantarflexionEnergy {
    /// The authors' Simulink model of Haeufle et al. (2020), unit conventions included.
    Haeufle2020,
    /// The same heat terms in the units of Umberger et al. (2003).
    Umberger2003,
}

impl From<PlantarflexionEnergy> for hill_core::energy::EnergyModel {
    fn from(e: PlantarflexionEnergy) -> Self {
        match e {
            PlantarflexionEnergy::Haeufle2020 => Self::Haeufle2020,
            PlantarflexionEnergy::Umberger2003 => Self::Umberger2003,
        }
    }
}

impl EnergyChoice {
    /// Return the core's model, `None` for no heat model.
    pub fn model(self) -> Option<hill_core::energy::EnergyModel> {
        match self {
            EnergyChoice::Haeufle2020 => Some(hill_core::energy::EnergyModel::Haeufle2020),
            EnergyChoice::Umberger2003 => Some(hill_core::energy::EnergyModel::Umberger2003),
            EnergyChoice::None => None,
        }
    }
}

/// Activation dynamics of `hill drive`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum DriveActivation {
    /// Umberger/He: a' = (u − a)(c₁ u + c₂), constants from the fast-twitch fraction FT.
    Umberger,
    /// First order, a' = (u − a)/tau_act.
    FirstOrder,
    /// None: q = u(t).
    None,
}

impl From<Activation> for ActivationModel {
    fn from(a: Activation) -> Self {
        match a {
            Activation::None => ActivationModel::None,
            Activation::FirstOrder => ActivationModel::FirstOrder,
            Activation::Hatze => ActivationModel::Hatze,
            Activation::Umberger => ActivationModel::Umberger,
            Activation::Millard => ActivationModel::Millard,
        }
    }
}

/// How the arm scenario defines the muscles' lengths.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum GeometryChoice {
    /// l_MTC polynomials in the elbow angle: the paper's arm (docs/reference/arm-scenario.md).
    Polynomials,
    /// Straight paths between attachment points (MuJoCo, rapier; docs/reference/site-elbow.md).
    Sites,
}

impl From<GeometryChoice> for Geometry {
    fn from(g: GeometryChoice) -> Self {
        match g {
            GeometryChoice::Polynomials => Geometry::Polynomials,
            GeometryChoice::Sites => Geometry::Sites,
        }
    }
}

/// A muscle of the scenario.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum MuscleChoice {
    /// The elbow flexor.
    Flexor,
    /// The elbow extensor.
    Extensor,
}

impl MuscleChoice {
    /// Return the section name (`flexor`, `extensor`).
    pub fn name(self) -> &'static str {
        match self {
            MuscleChoice::Flexor => "flexor",
            MuscleChoice::Extensor => "extensor",
        }
    }
}

/// An element curve of `hill curves`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Curve {
    /// Force–length: l_CE, F_isom, F_CE = q F_isom F_max, F_PEE (Eq. 2, 12).
    Fl,
    /// Force–velocity at --l-ce and --q: dot_l_CE, F_CE of both models (Eq. 3, 8).
    Fv,
    /// Parallel elastic element: l_CE, F_PEE (Eq. 12).
    Pee,
    /// Serial elastic element: l_SEE, F_SEE (Eq. 14).
    See,
    /// Serial damping element: F_MTC, damping coefficient d_SE (N·s/m) (Eq. 13).
    Sde,
}
