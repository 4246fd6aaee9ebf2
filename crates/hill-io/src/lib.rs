//! Files of the hill model, shared by the `hill` command line and the Python bindings:
//! parameter files (the TOML format read by `hill --params`; below), sweep grids
//! (`hill sweep --grid`, `hill.sweep_arm(path)`: [`load_grid`], [`Grid`]) and the CSV
//! tables of states (`hill eval`: [`StatesReader`], on [`CsvTable`]).
//!
//! A file has up to three sections, each optional, each key optional; a missing key
//! keeps the value of the scenario the file is applied to:
//!
//! ```toml
//! [flexor]            # MuscleParams::NAMES (docs/reference/model.md), e.g. F_max, q_0
//! F_max = 1500
//!
//! [extensor]          # the same keys
//!
//! [arm]               # docs/reference/arm-scenario.md names
//! q_flex = 0.7
//! flex_lmtc = [0.286, -0.014, -0.00396]
//! activation = "first-order"
//! ```
//!
//! [`render_params`] writes the complete file; [`parse_params`] reads it back exactly.
//!
//! ```
//! use hill_core::ArmScenario;
//! let base = ArmScenario::default();
//! let s = hill_io::parse_params("[flexor]\nF_max = 1500\n", &base)?;
//! assert_eq!(s.flexor.f_max, 1500.0);
//! assert_eq!(hill_io::parse_params(&hill_io::render_params(&s), &base)?, s);
//! # Ok::<(), hill_io::ParamsFileError>(())
//! ```
#![deny(missing_docs)]

mod driven;
mod error;
mod grid;
mod keys;
mod parse;
mod printable;
mod render;
pub mod signals;
mod states;
mod table;

pub use driven::{DrivenParamsFile, load_driven_params, parse_driven_params};
pub use error::ParamsFileError;
pub use grid::{
    Grid, GridError, GridFileError, MAX_RUNS, MODEL_COLUMN, is_result_column, load_grid,
    parse_grid_csv, parse_grid_toml, unknown_parameter,
};
pub use keys::{ARM_KEYS, ENERGY_KEYS, MUSCLE_KEYS, SECTIONS, alternatives, closest};
pub use parse::{load_params, parse_params};
pub use printable::{Printable, printable};
pub use render::{render_muscle, render_params};
pub use states::{MUSCLE, MUSCLE_NAMES, STATE_COLUMNS, State, StatesReader};
pub use table::{CsvError, CsvTable, unknown_column};
