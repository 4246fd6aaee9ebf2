//! Sweep grids: the parameter sets of many arm runs, read from a file shared by the
//! `hill sweep` command and the Python package. A grid is a list of parameter names (as
//! [`ArmScenario::set`] spells them: `q_flex`, `flex_lmtc[0]`, `flexor.F_max`, …) and
//! one value per name and run: the cartesian product of the axes of a TOML file (last
//! axis varying fastest), or the rows of a CSV file.
//!
//! ```
//! let g = hill_io::parse_grid_toml("q_flex = [0.5, 0.7]\n[flexor]\nF_max = [1000, 1500]\n")?;
//! assert_eq!(g.names(), ["q_flex", "flexor.F_max"]);
//! assert_eq!(g.len(), 4);
//! assert_eq!(g.values(1), [0.5, 1500.0]);
//! let s = g.scenario(&hill_core::ArmScenario::default(), 3)?;
//! assert_eq!((s.arm.q_flex, s.flexor.f_max), (0.7, 1500.0));
//! # Ok::<(), hill_io::GridError>(())
//! ```

mod error;
mod parse;

use std::path::Path;

use hill_core::{ArmScenario, ModelVariant};

pub use error::{GridError, GridFileError, unknown_parameter};
pub use parse::{MODEL_COLUMN, is_result_column, parse_grid_csv, parse_grid_toml};

/// The most runs one grid may describe.
pub const MAX_RUNS: usize = 10_000_000;

/// The parameter sets of a sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct Grid {
    /// Parameter names, in file order.
    names: Vec<String>,
    /// The values of each run.
    runs: Runs,
    /// The model of each run (a CSV grid's `model` column), or empty.
    models: Vec<ModelVariant>,
}

/// How the runs' values are stored.
#[derive(Debug, Clone, PartialEq)]
enum Runs {
    /// One axis per name; the runs are the cartesian product, the last axis varying fastest.
    Product(Vec<Vec<f64>>),
    /// One row of values per run.
    Rows(Vec<Vec<f64>>),
}

impl Grid {
    /// Return the parameter names, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// Return the number of runs.
    pub fn len(&self) -> usize {
        match &self.runs {
            Runs::Product(axes) => axes.iter().map(Vec::len).product(),
            Runs::Rows(rows) => rows.len(),
        }
    }

    /// Return whether the grid has no runs (never true for a parsed grid).
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Return the values of run `i`, in [`Grid::names`] order.
    ///
    /// # Panics
    /// If `i ≥ len()`.
    pub fn values(&self, mut i: usize) -> Vec<f64> {
        match &self.runs {
            Runs::Rows(rows) => rows[i].clone(),
            Runs::Product(axes) => {
                let mut v = vec![0.0; axes.len()];
                for (slot, axis) in v.iter_mut().zip(axes).rev() {
                    *slot = axis[i % axis.len()];
                    i /= axis.len();
                }
                v
            }
        }
    }

    /// Return the model run `i` names (a CSV grid's `model` column), if the grid has one.
    pub fn model(&self, i: usize) -> Option<ModelVariant> {
        self.models.get(i).copied()
    }

    /// Return one column per name with the values of every run (run order).
    pub fn columns(&self) -> Vec<Vec<f64>> {
        let mut cols = vec![Vec::with_capacity(self.len()); self.names.len()];
        for i in 0..self.len() {
            for (col, x) in cols.iter_mut().zip(self.values(i)) {
                col.push(x);
            }
        }
        cols
    }

    /// Return `base` with the values of run `i` set.
    ///
    /// # Errors
    /// [`GridError::UnknownParameter`] for a name `base` does not have (a parsed grid's
    /// names are all known).
    ///
    /// # Panics
    /// If `i ≥ len()`.
    pub fn scenario(&self, base: &ArmScenario, i: usize) -> Result<ArmScenario, GridError> {
        let mut s = *base;
        for (name, x) in self.names.iter().zip(self.values(i)) {
            s.set(name, x)
                .map_err(|_| GridError::UnknownParameter { line: None, name: name.clone() })?;
        }
        Ok(s)
    }
}

/// Read the grid file at `path`: `.toml` (axes) or `.csv` (rows), by its extension.
///
/// # Errors
/// [`GridFileError::Extension`], [`GridFileError::Read`], or [`GridFileError::Grid`]
/// with the [`GridError`] of the text.
pub fn load_grid(path: impl AsRef<Path>) -> Result<Grid, GridFileError> {
    let path = path.as_ref();
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    let parse = match ext.as_deref() {
        Some("toml") => parse_grid_toml,
        Some("csv") => parse_grid_csv,
        _ => return Err(GridFileError::Extension { path: path.to_path_buf() }),
    };
    let text = std::fs::read_to_string(path)
        .map_err(|source| GridFileError::Read { path: path.to_path_buf(), source })?;
    parse(&text).map_err(|error| GridFileError::Grid { path: path.to_path_buf(), error })
}
