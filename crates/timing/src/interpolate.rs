//! How a controller fills in between two samples, as ROS 2's joint_trajectory_controller does
//! (`joint_trajectory_controller::Trajectory::interpolate_between_points`): linear from positions,
//! a cubic from positions and velocities, a quintic from positions, velocities and accelerations.

use std::fmt;
use std::str::FromStr;

/// The interpolation between samples.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Interpolation {
    /// Straight lines between positions.
    Linear,
    /// Cubic Hermite: positions and velocities at both ends.
    #[default]
    Cubic,
    /// Quintic: positions, velocities and accelerations at both ends.
    Quintic,
}

impl Interpolation {
    /// Every kind.
    pub const ALL: [Interpolation; 3] = [
        Interpolation::Linear,
        Interpolation::Cubic,
        Interpolation::Quintic,
    ];

    /// `linear`, `cubic` or `quintic`.
    pub fn as_str(self) -> &'static str {
        match self {
            Interpolation::Linear => "linear",
            Interpolation::Cubic => "cubic",
            Interpolation::Quintic => "quintic",
        }
    }

    /// The value at `tau` in `[0, h]` between `(p0, v0, a0)` at 0 and `(p1, v1, a1)` at `h`.
    pub fn at(self, start: [f64; 3], end: [f64; 3], h: f64, tau: f64) -> f64 {
        let ([p0, v0, a0], [p1, v1, a1]) = (start, end);
        let c = match self {
            Interpolation::Linear => [p0, (p1 - p0) / h, 0.0, 0.0, 0.0, 0.0],
            Interpolation::Cubic => [
                p0,
                v0,
                (3.0 * (p1 - p0) - (2.0 * v0 + v1) * h) / (h * h),
                (2.0 * (p0 - p1) + (v0 + v1) * h) / (h * h * h),
                0.0,
                0.0,
            ],
            Interpolation::Quintic => {
                let (h2, h3) = (h * h, h * h * h);
                [
                    p0,
                    v0,
                    0.5 * a0,
                    (20.0 * (p1 - p0) - (8.0 * v1 + 12.0 * v0) * h - (3.0 * a0 - a1) * h2)
                        / (2.0 * h3),
                    (30.0 * (p0 - p1) + (14.0 * v1 + 16.0 * v0) * h + (3.0 * a0 - 2.0 * a1) * h2)
                        / (2.0 * h3 * h),
                    (12.0 * (p1 - p0) - 6.0 * (v1 + v0) * h + (a1 - a0) * h2) / (2.0 * h3 * h2),
                ]
            }
        };
        c.iter().rev().fold(0.0, |acc, &k| acc * tau + k)
    }
}

impl fmt::Display for Interpolation {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Interpolation {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Interpolation::ALL
            .into_iter()
            .find(|i| i.as_str() == s)
            .ok_or_else(|| {
                format!("unknown interpolation `{s}` (expected linear, cubic or quintic)")
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(200))]

        /// Each interpolation reproduces the polynomials of its degree exactly, and matches
        /// the end values it is given.
        #[test]
        fn each_kind_reproduces_its_degree(
            c in prop::array::uniform6(-2.0..2.0f64),
            h in 0.001..2.0f64,
            frac in 0.0..1.0f64,
        ) {
            for (kind, degree) in [
                (Interpolation::Linear, 1),
                (Interpolation::Cubic, 3),
                (Interpolation::Quintic, 5),
            ] {
                let poly = |t: f64| c[..=degree].iter().rev().fold(0.0, |a, &k| a * t + k);
                let d1 = |t: f64| (1..=degree).rev().fold(0.0, |a, k| a * t + k as f64 * c[k]);
                let d2 = |t: f64| {
                    (2..=degree).rev().fold(0.0, |a, k| a * t + (k * (k - 1)) as f64 * c[k])
                };
                let state = |t: f64| [poly(t), d1(t), d2(t)];
                let tau = frac * h;
                let got = kind.at(state(0.0), state(h), h, tau);
                let scale = 1.0 + c.iter().map(|v| v.abs()).sum::<f64>() * (1.0 + h).powi(5);
                prop_assert!((got - poly(tau)).abs() < 1e-9 * scale, "{kind}: {got} vs {}", poly(tau));
                prop_assert!((kind.at(state(0.0), state(h), h, h) - poly(h)).abs() < 1e-9 * scale);
            }
        }
    }

    #[test]
    fn names_round_trip() {
        for kind in Interpolation::ALL {
            assert_eq!(kind.as_str().parse::<Interpolation>(), Ok(kind));
        }
        assert!("spline".parse::<Interpolation>().is_err());
    }
}
