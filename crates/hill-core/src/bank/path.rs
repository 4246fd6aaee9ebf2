//! The MTC path over one engine step: `l_MTC(t)` on `[t₀, t₀ + dt]` as the cubic Hermite
//! interpolant of the lengths and velocities at both ends, so `l̇_MTC(t)` is its derivative
//! and `l̈_MTC(t)` its second derivative.

/// The MTC path over one engine step `[t0, t0 + dt]`: cubic Hermite in time through
/// `(l_MTC, l̇_MTC)` at both ends.
///
/// An engine that knows only the start of the step (the lengths at `t0`) passes the
/// linear path `l_mtc = [l0, l0 + dt·v0]`, `dot_l_mtc = [v0, v0]`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSegment {
    /// Start time `t0` (s).
    pub t0: f64,
    /// Step length `dt` (s, ≥ 0; 0 holds the start point).
    pub dt: f64,
    /// `l_MTC` at the start and the end (m).
    pub l_mtc: [f64; 2],
    /// `l̇_MTC` at the start and the end (m/s).
    pub dot_l_mtc: [f64; 2],
}

impl PathSegment {
    /// A segment that holds `l_mtc` (m) with velocity `dot_l_mtc` (m/s) at `t0` (length 0).
    pub fn point(t0: f64, l_mtc: f64, dot_l_mtc: f64) -> Self {
        PathSegment { t0, dt: 0.0, l_mtc: [l_mtc; 2], dot_l_mtc: [dot_l_mtc; 2] }
    }

    /// Return `(l_MTC, l̇_MTC)` (m, m/s) at time `t`: the Hermite cubic and its derivative.
    ///
    /// ```text
    /// s = (t − t0)/dt,  l(s) = h00 l0 + h10 dt v0 + h01 l1 + h11 dt v1
    /// ```
    #[inline]
    pub fn at(&self, t: f64) -> (f64, f64) {
        let (l, dl, _) = self.at_with_acceleration(t);
        (l, dl)
    }

    /// Return `(l_MTC, l̇_MTC, l̈_MTC)` (m, m/s, m/s²) at time `t`.
    ///
    /// A zero-length segment moves on with its start velocity and no acceleration.
    #[inline]
    pub fn at_with_acceleration(&self, t: f64) -> (f64, f64, f64) {
        let [l0, l1] = self.l_mtc;
        let [v0, v1] = self.dot_l_mtc;
        if self.dt <= 0.0 {
            return (l0 + v0 * (t - self.t0), v0, 0.0);
        }
        let h = self.dt;
        let s = (t - self.t0) / h;
        let (s2, s3) = (s * s, s * s * s);
        let l = (2.0 * s3 - 3.0 * s2 + 1.0) * l0
            + (s3 - 2.0 * s2 + s) * h * v0
            + (-2.0 * s3 + 3.0 * s2) * l1
            + (s3 - s2) * h * v1;
        let dl = ((6.0 * s2 - 6.0 * s) * (l0 - l1)) / h
            + (3.0 * s2 - 4.0 * s + 1.0) * v0
            + (3.0 * s2 - 2.0 * s) * v1;
        let ddl = ((12.0 * s - 6.0) * (l0 - l1)) / (h * h)
            + ((6.0 * s - 4.0) * v0 + (6.0 * s - 2.0) * v1) / h;
        (l, dl, ddl)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The Hermite cubic through a cubic's values and slopes is that cubic.
    #[test]
    fn a_cubic_path_is_reproduced_with_its_derivatives() {
        let c = |t: f64| 0.3 + 0.2 * t - 1.5 * t * t + 4.0 * t * t * t;
        let dc = |t: f64| 0.2 - 3.0 * t + 12.0 * t * t;
        let ddc = |t: f64| -3.0 + 24.0 * t;
        let (t0, dt) = (0.1, 0.05);
        let p =
            PathSegment { t0, dt, l_mtc: [c(t0), c(t0 + dt)], dot_l_mtc: [dc(t0), dc(t0 + dt)] };
        for k in 0..=10 {
            let t = t0 + dt * k as f64 / 10.0;
            let (l, dl, ddl) = p.at_with_acceleration(t);
            assert!((l - c(t)).abs() < 1e-14, "{t}");
            assert!((dl - dc(t)).abs() < 1e-12, "{t}");
            assert!((ddl - ddc(t)).abs() < 1e-9, "{t}: {ddl} vs {}", ddc(t));
        }
    }

    #[test]
    fn a_point_moves_on_with_its_velocity() {
        let p = PathSegment::point(1.0, 0.25, -0.1);
        assert_eq!(p.at_with_acceleration(1.5), (0.2, -0.1, 0.0));
    }
}
