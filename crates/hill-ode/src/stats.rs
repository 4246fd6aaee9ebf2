//! Work counters of an integration: right-hand-side calls, accepted and rejected steps,
//! retries after recoverable stage failures.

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
    /// Trial steps (and initial-step probes) retried at a quarter of their size because a
    /// stage failed with an error that [`System::is_recoverable`](crate::System::is_recoverable)
    /// accepts; not counted in [`Self::rejected`].
    pub stage_retries: u64,
}
