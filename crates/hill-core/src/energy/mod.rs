//! Energy of the muscle–tendon complex: the mechanical power and work of
//! each element ([`mechanical`]) and the metabolic heat and work of the authors' 2020
//! energy-expenditure model ([`metabolic`], docs/reference/energy.md).

pub mod mechanical;
pub mod metabolic;

pub use mechanical::{ElementPowers, MechanicalWork};
pub use metabolic::{
    EnergyModel, EnergyParams, EnergySpec, EnergyTotals, HeatRates, MetabolicState,
};
