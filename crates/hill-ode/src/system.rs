//! The problem: a system of ODEs `y' = f(t, y)` with a state of `N` components
//! ([`System`]), implemented by the user's type or by a closure ([`FnSystem`]).

use nalgebra::SVector;

/// A system of ordinary differential equations `y' = f(t, y)` of dimension `N`.
pub trait System<const N: usize> {
    /// Error the right-hand side may return; use [`core::convert::Infallible`] if none.
    type Error;

    /// Write `dy = f(t, y)`.
    ///
    /// # Errors
    /// Any `Self::Error`; the integrator stops with [`SolveError::System`](crate::SolveError::System) at `t`.
    fn rhs(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>)
    -> Result<(), Self::Error>;

    /// Return whether a shorter step may avoid `error`, returned by [`Self::rhs`] at a
    /// trial stage or the initial-step probe (e.g. a trial state outside the model's
    /// domain). The integrator then retries that step at a quarter of its size, up to ten
    /// times in a row; any other error (invalid parameters, singular coefficients) ends
    /// the integration at once with the error and its time.
    ///
    /// The default is `false`: nothing is retried unless the system says so. Non-finite
    /// derivatives ([`SolveError::NonFiniteDerivative`](crate::SolveError::NonFiniteDerivative))
    /// are never retried.
    fn is_recoverable(&self, error: &Self::Error) -> bool {
        let _ = error;
        false
    }
}

impl<S: System<N> + ?Sized, const N: usize> System<N> for &S {
    type Error = S::Error;

    fn rhs(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) -> Result<(), S::Error> {
        (**self).rhs(t, y, dy)
    }

    fn is_recoverable(&self, error: &S::Error) -> bool {
        (**self).is_recoverable(error)
    }
}

/// A [`System`] made from a closure `f(t, y, dy) -> Result<(), E>`.
///
/// ```
/// use core::convert::Infallible;
/// use hill_ode::{FnSystem, System};
/// use nalgebra::SVector;
/// let sys = FnSystem::new(|_t, y: &SVector<f64, 1>, dy: &mut SVector<f64, 1>| {
///     dy[0] = -y[0];
///     Ok::<(), Infallible>(())
/// });
/// let mut dy = SVector::zeros();
/// sys.rhs(0.0, &SVector::<f64, 1>::new(2.0), &mut dy).unwrap();
/// assert_eq!(dy[0], -2.0);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct FnSystem<F>(pub F);

impl<F> FnSystem<F> {
    /// Wrap `f`; the bound lets the compiler infer the closure's argument types.
    pub fn new<E, const N: usize>(f: F) -> Self
    where
        F: Fn(f64, &SVector<f64, N>, &mut SVector<f64, N>) -> Result<(), E>,
    {
        FnSystem(f)
    }
}

impl<F, E, const N: usize> System<N> for FnSystem<F>
where
    F: Fn(f64, &SVector<f64, N>, &mut SVector<f64, N>) -> Result<(), E>,
{
    type Error = E;

    fn rhs(&self, t: f64, y: &SVector<f64, N>, dy: &mut SVector<f64, N>) -> Result<(), E> {
        (self.0)(t, y, dy)
    }
}
