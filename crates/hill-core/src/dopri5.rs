//! Dormand–Prince 5(4) integrator (work in progress by the integrator helper).
