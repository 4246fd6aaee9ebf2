//! Events: zero crossings of functions `g(t, y)` ([`Event`], collected in an
//! [`EventSet`]), detected from the sign of `g` at step ends and located by Brent's
//! method on the dense output to a few ulps of `t`; terminal events stop the integration.

use nalgebra::SVector;

use crate::dense::DenseStep;
use crate::error::SolveError;
use crate::tableau::ROOT_ITERATIONS;
use crate::{math, roots};

/// The sense of a zero crossing of an event function.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Direction {
    /// From `g < 0` to `g ≥ 0`.
    Rising,
    /// From `g > 0` to `g ≤ 0`.
    Falling,
    /// Either sense.
    #[default]
    Either,
}

impl Direction {
    /// Return the crossing sense of `g₀ → g₁` if it matches this filter.
    #[inline]
    pub(crate) fn crossing(self, g0: f64, g1: f64) -> Option<Direction> {
        let sense = if g0 < 0.0 && g1 >= 0.0 {
            Direction::Rising
        } else if g0 > 0.0 && g1 <= 0.0 {
            Direction::Falling
        } else {
            return None;
        };
        (self == Direction::Either || self == sense).then_some(sense)
    }
}

/// An event function `g(system, t, y) → f64` whose zero crossings are located.
///
/// Build with [`Event::new`] and refine with [`Event::rising`], [`Event::falling`],
/// [`Event::terminal`]. `g` receives the system so it may call [`System::rhs`](crate::System::rhs) (e.g. an
/// acceleration whose zero marks a velocity extremum). Crossings are detected from the
/// signs of `g` at step ends (two crossings within one step cancel) and refined by
/// Brent's method on the dense output to a few ulps of `t`. A non-finite `g` (e.g. NaN
/// returned when the `rhs` call inside `g` fails) stops with [`SolveError::NonFiniteEvent`].
///
/// ```
/// use hill_ode::{Direction, Event};
/// use nalgebra::SVector;
/// struct Ball;
/// let ground = Event::new(|_: &Ball, _t, y: &SVector<f64, 2>| y[0]).falling().terminal();
/// assert!(ground.is_terminal());
/// assert_eq!(ground.direction(), Direction::Falling);
/// ```
#[derive(Debug, Clone, Copy)]
pub struct Event<G: ?Sized> {
    pub(crate) direction: Direction,
    pub(crate) terminal: bool,
    /// `g` at the start of the current step.
    pub(crate) g_start: f64,
    /// Root located in the current step and its sense, until reported.
    pub(crate) root: Option<(f64, Direction)>,
    pub(crate) g: G,
}

/// The unsized form of [`Event`] that an [`EventSet`] hands to the integrator.
pub type DynEvent<'a, S, const N: usize> = Event<dyn FnMut(&S, f64, &SVector<f64, N>) -> f64 + 'a>;

impl<G> Event<G> {
    /// Return a non-terminal event on `g` that fires in either direction.
    pub fn new<S, const N: usize>(g: G) -> Self
    where
        G: FnMut(&S, f64, &SVector<f64, N>) -> f64,
    {
        Event { direction: Direction::Either, terminal: false, g_start: f64::NAN, root: None, g }
    }

    /// Return this event firing only on `direction` crossings.
    pub fn with_direction(mut self, direction: Direction) -> Self {
        self.direction = direction;
        self
    }

    /// Return this event firing only where `g` rises through zero.
    pub fn rising(self) -> Self {
        self.with_direction(Direction::Rising)
    }

    /// Return this event firing only where `g` falls through zero.
    pub fn falling(self) -> Self {
        self.with_direction(Direction::Falling)
    }

    /// Return this event stopping the integration when it fires.
    pub fn terminal(mut self) -> Self {
        self.terminal = true;
        self
    }
}

impl<G: ?Sized> Event<G> {
    /// Return the crossing direction this event reacts to.
    pub fn direction(&self) -> Direction {
        self.direction
    }

    /// Return whether this event stops the integration.
    pub fn is_terminal(&self) -> bool {
        self.terminal
    }
}

/// A fixed collection of [`Event`]s, indexed `0..len()`.
///
/// Implemented for `()` (no events), a single [`Event`], tuples of up to six events
/// with different closure types, arrays and slices of events, and `&mut` of any of these.
pub trait EventSet<S, const N: usize> {
    /// Return the number of events.
    fn len(&self) -> usize;

    /// Return whether there are no events.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Return event `index`, or `None` if `index ≥ len()`.
    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>>;
}

impl<S, const N: usize> EventSet<S, N> for () {
    fn len(&self) -> usize {
        0
    }

    fn get(&mut self, _index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        None
    }
}

impl<S, const N: usize, E: EventSet<S, N> + ?Sized> EventSet<S, N> for &mut E {
    fn len(&self) -> usize {
        (**self).len()
    }

    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        (**self).get(index)
    }
}

impl<S, const N: usize, G> EventSet<S, N> for Event<G>
where
    G: FnMut(&S, f64, &SVector<f64, N>) -> f64,
{
    fn len(&self) -> usize {
        1
    }

    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        (index == 0).then_some(self as &mut DynEvent<'_, S, N>)
    }
}

impl<S, const N: usize, G> EventSet<S, N> for [Event<G>]
where
    G: FnMut(&S, f64, &SVector<f64, N>) -> f64,
{
    fn len(&self) -> usize {
        <[Event<G>]>::len(self)
    }

    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        self.get_mut(index).map(|e| e as &mut DynEvent<'_, S, N>)
    }
}

impl<S, const N: usize, const M: usize, G> EventSet<S, N> for [Event<G>; M]
where
    G: FnMut(&S, f64, &SVector<f64, N>) -> f64,
{
    fn len(&self) -> usize {
        M
    }

    fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
        self.get_mut(index).map(|e| e as &mut DynEvent<'_, S, N>)
    }
}

/// Implement [`EventSet`] for a tuple of events `(Event<G0>, Event<G1>, …)`.
macro_rules! tuple_event_set {
    ($len:literal; $($idx:tt $g:ident),+) => {
        impl<S, const N: usize, $($g),+> EventSet<S, N> for ($(Event<$g>,)+)
        where
            $($g: FnMut(&S, f64, &SVector<f64, N>) -> f64,)+
        {
            fn len(&self) -> usize {
                $len
            }

            fn get(&mut self, index: usize) -> Option<&mut DynEvent<'_, S, N>> {
                match index {
                    $($idx => Some(&mut self.$idx as &mut DynEvent<'_, S, N>),)+
                    _ => None,
                }
            }
        }
    };
}

tuple_event_set!(1; 0 G0);
tuple_event_set!(2; 0 G0, 1 G1);
tuple_event_set!(3; 0 G0, 1 G1, 2 G2);
tuple_event_set!(4; 0 G0, 1 G1, 2 G2, 3 G3);
tuple_event_set!(5; 0 G0, 1 G1, 2 G2, 3 G3, 4 G4);
tuple_event_set!(6; 0 G0, 1 G1, 2 G2, 3 G3, 4 G4, 5 G5);

/// A located zero crossing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EventHit<const N: usize> {
    /// Index of the event in its [`EventSet`].
    pub index: usize,
    /// Crossing time (units of `t`), on the side of the root where `g` has its new sign.
    pub t: f64,
    /// State at `t` from the dense output.
    pub y: SVector<f64, N>,
    /// Sense of the crossing ([`Direction::Rising`] or [`Direction::Falling`]).
    pub direction: Direction,
    /// Whether the event stopped the integration.
    pub terminal: bool,
}

/// Return `g(t, y)` of event `index`, rejecting a non-finite value.
pub(crate) fn g_checked<S, E, const N: usize>(
    ev: &mut DynEvent<'_, S, N>,
    system: &S,
    index: usize,
    t: f64,
    y: &SVector<f64, N>,
) -> Result<f64, SolveError<E>> {
    let g = (ev.g)(system, t, y);
    if g.is_finite() { Ok(g) } else { Err(SolveError::NonFiniteEvent { t, index }) }
}

/// Locate the root of `g(t, u(t))` on the dense output `u` where `g` goes `g₀ → g₁`.
///
/// Brent's method to a bracket of a few ulps; returns the bracket end where `g` already
/// has its new sign (or is zero), so the crossing is not seen again from there.
pub(crate) fn locate_root<S, E, const N: usize>(
    ev: &mut DynEvent<'_, S, N>,
    system: &S,
    index: usize,
    dense: &DenseStep<N>,
    g0: f64,
    g1: f64,
) -> Result<f64, SolveError<E>> {
    let (ta, tb) = (dense.t_start, dense.t_end);
    if g1 == 0.0 {
        return Ok(tb);
    }
    let scale = math::max(math::abs(ta), math::abs(tb));
    let mut g = |t: f64| g_checked(ev, system, index, t, &dense.eval(t));
    let (b, fb, c) = match roots::brent(&mut g, (ta, g0), (tb, g1), scale, ROOT_ITERATIONS)? {
        roots::Bracket::Converged { root, other } | roots::Bracket::Exhausted { root, other } => {
            (root.0, root.1, other.0)
        }
    };
    Ok(if fb == 0.0 || (fb > 0.0) == (g1 > 0.0) { b } else { c })
}

/// Take the earliest unreported root at or before `t_stop` out of `events`.
pub(crate) fn next_root<S, const N: usize, Ev: EventSet<S, N> + ?Sized>(
    events: &mut Ev,
    t_stop: f64,
) -> Option<(usize, f64, Direction, bool)> {
    let mut best: Option<(usize, f64)> = None;
    for index in 0..events.len() {
        if let Some((t, _)) = events.get(index).and_then(|ev| ev.root)
            && t <= t_stop
            && best.is_none_or(|(_, tb)| t < tb)
        {
            best = Some((index, t));
        }
    }
    let ev = events.get(best?.0)?;
    let (t, sense) = ev.root.take()?;
    Some((best?.0, t, sense, ev.terminal))
}
