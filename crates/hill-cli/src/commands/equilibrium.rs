//! `hill equilibrium`: the CE length of the static equilibrium (paper section 2.6,
//! the force balance of Eq. 1 with all velocities zero) of one muscle at `l_MTC` and `q`.

use std::io::Write;

use crate::args::{EquilibriumArgs, MuscleChoice};
use crate::error::{self, CliError};
use crate::render::{emit, num};

/// Run `hill equilibrium`: print `l_CE` (m).
///
/// # Errors
/// A bad parameter file or muscle parameter, no equilibrium (exit 2), write errors.
pub fn run(a: &EquilibriumArgs, out: &mut dyn Write) -> Result<(), CliError> {
    let s = super::load_scenario(a.params.as_deref())?;
    let p = match a.muscle {
        MuscleChoice::Flexor => s.flexor,
        MuscleChoice::Extensor => s.extensor,
    };
    let l_ce = p.validate()?.equilibrium_l_ce(a.l_mtc, a.q)?;
    let l_ce = error::finite(|| "l_CE".into(), l_ce)?;
    emit(None, out, &format!("{}\n", num(l_ce)))
}
