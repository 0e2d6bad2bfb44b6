//! The time law `s(t)` that TOPP-RA gives: `s_dot^2` at the grid points, a constant `s_ddot` on
//! each stage, so `s` is piecewise quadratic in `t` and `s_dot` piecewise linear.

use crate::error::TimingError;

/// `s(t)` on a grid: `x_i = s_dot(s_i)^2`, `u_i = (x_{i+1} - x_i) / (2 Delta_i)` on stage `i`.
#[derive(Clone, Debug, PartialEq)]
pub struct TimeLaw {
    s: Vec<f64>,
    x: Vec<f64>,
    /// `t_i`, the time at which `s_i` is reached.
    t: Vec<f64>,
}

/// `s`, `s_dot` and `s_ddot` at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PathState {
    /// The path parameter.
    pub s: f64,
    /// `ds/dt`.
    pub s_dot: f64,
    /// `d^2 s / dt^2`.
    pub s_ddot: f64,
}

impl TimeLaw {
    /// The law through `x` at the grid `s` (both of one length, `x >= 0`, positive inside).
    ///
    /// # Errors
    ///
    /// [`TimingError::Stops`] when `x` is 0 at both ends of a stage (the law would never leave
    /// it), [`TimingError::Grid`] for grids of different lengths.
    pub fn from_grid(s: Vec<f64>, x: Vec<f64>) -> Result<Self, TimingError> {
        if s.len() != x.len() || s.len() < 2 {
            return Err(TimingError::Grid {
                points: s.len(),
                constraints: x.len(),
            });
        }
        let mut t = Vec::with_capacity(s.len());
        t.push(0.0);
        for i in 0..s.len() - 1 {
            // Constant u: s_dot is linear in t, so the stage takes 2 Delta / (s_dot_i + s_dot_i+1).
            let speed = x[i].sqrt() + x[i + 1].sqrt();
            if speed <= 0.0 || !speed.is_finite() {
                return Err(TimingError::Stops { s: s[i] });
            }
            t.push(t[i] + 2.0 * (s[i + 1] - s[i]) / speed);
        }
        Ok(Self { s, x, t })
    }

    /// The same path run `factor` times slower (`factor >= 1` keeps every limit met):
    /// `s_dot / factor`, `s_ddot / factor^2`.
    pub fn slowed(&self, factor: f64) -> Self {
        Self {
            s: self.s.clone(),
            x: self.x.iter().map(|x| x / (factor * factor)).collect(),
            t: self.t.iter().map(|t| t * factor).collect(),
        }
    }

    /// The time to run the whole path.
    pub fn duration(&self) -> f64 {
        self.t.last().copied().unwrap_or(0.0)
    }

    /// The grid.
    pub fn grid(&self) -> &[f64] {
        &self.s
    }

    /// `s_dot^2` at the grid points.
    pub fn squared_speeds(&self) -> &[f64] {
        &self.x
    }

    /// The time at each grid point.
    pub fn times(&self) -> &[f64] {
        &self.t
    }

    /// `s_ddot` on stage `i` (between grid points `i` and `i + 1`).
    pub fn stage_acceleration(&self, i: usize) -> f64 {
        (self.x[i + 1] - self.x[i]) / (2.0 * (self.s[i + 1] - self.s[i]))
    }

    /// `s`, `s_dot`, `s_ddot` at time `t` (clamped to `[0, duration]`; at a stage boundary the
    /// acceleration is the later stage's, at the end the last one's).
    pub fn at(&self, t: f64) -> PathState {
        let n = self.s.len() - 1;
        let t = t.clamp(0.0, self.duration());
        // The stage i with t_i <= t < t_i+1.
        let i = self
            .t
            .partition_point(|&ti| ti <= t)
            .saturating_sub(1)
            .min(n - 1);
        let u = self.stage_acceleration(i);
        let tau = t - self.t[i];
        let v0 = self.x[i].sqrt();
        PathState {
            s: (self.s[i] + v0 * tau + 0.5 * u * tau * tau).min(self.s[n]),
            s_dot: (v0 + u * tau).max(0.0),
            s_ddot: u,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_law_passes_through_its_grid_with_continuous_speed() {
        let s = vec![0.0, 0.25, 0.75, 1.0];
        let x = vec![0.0, 4.0, 4.0, 0.0];
        let law = TimeLaw::from_grid(s.clone(), x.clone()).unwrap_or_else(|e| panic!("{e}"));
        assert!((law.duration() - 0.75).abs() < 1e-15);
        for (i, (&si, &xi)) in s.iter().zip(&x).enumerate() {
            let state = law.at(law.times()[i]);
            assert!((state.s - si).abs() < 1e-15 && (state.s_dot - xi.sqrt()).abs() < 1e-15);
        }
        assert_eq!(law.at(0.1).s_ddot, 8.0);
        let slow = law.slowed(2.0);
        assert!((slow.duration() - 1.5).abs() < 1e-15);
        assert!((slow.at(0.2).s - law.at(0.1).s).abs() < 1e-15);
        assert!(TimeLaw::from_grid(vec![0.0, 0.5, 1.0], vec![0.0, 0.0, 1.0]).is_err());
    }
}
