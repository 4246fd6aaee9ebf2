//! Work counters of an integration: right-hand-side calls, accepted and rejected steps.

/// Work counters of an integration.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// Right-hand-side evaluations (see the module docs for the accounting).
    pub nfev: u64,
    /// Accepted steps.
    pub accepted: u64,
    /// Rejected step attempts (error estimate > 1), including any before the first
    /// accepted step (Hairer's `nrejct` omits those).
    pub rejected: u64,
}
