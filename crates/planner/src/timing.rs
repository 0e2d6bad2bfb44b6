//! Time scaling `tau(t)` of a plan (issue "Beyond the paper", point 2).
//!
//! A plan is computed in `tau`: its joint path does not depend on `t_f`. The planner samples
//! `N + 1` instants evenly in time, `t_k = k t_f / N`, at `tau_k = s(k / N)` for the profile `s`.
//! Joint speeds then scale as `1 / t_f` and accelerations as `1 / t_f^2`, so one plan at any
//! `t_f` gives the smallest `t_f` that keeps every joint inside its limits
//! ([`crate::LimitCheck::fastest_duration`]).

use std::fmt;
use std::str::FromStr;

/// The profile `tau = s(u)`, `u = t / t_f`, of a plan: `s(0) = 0`, `s(1) = 1`, increasing.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum TimeScaling {
    /// `s = u`: the paper's constant rate (joint speeds jump at both ends).
    #[default]
    Linear,
    /// `s = 3u^2 - 2u^3`: zero velocity at both ends.
    Cubic,
    /// `s = 10u^3 - 15u^4 + 6u^5`: zero velocity and acceleration at both ends.
    Quintic,
    /// Trapezoidal velocity: constant acceleration over the first quarter of `t_f`, constant
    /// speed, constant deceleration over the last quarter.
    Trapezoidal,
}

/// The fraction of `t_f` the trapezoidal profile spends accelerating (and decelerating).
pub const TRAPEZOIDAL_BLEND: f64 = 0.25;

impl TimeScaling {
    /// Every profile.
    pub const ALL: [TimeScaling; 4] = [
        TimeScaling::Linear,
        TimeScaling::Cubic,
        TimeScaling::Quintic,
        TimeScaling::Trapezoidal,
    ];

    /// `linear`, `cubic`, `quintic` or `trapezoidal`.
    pub fn as_str(self) -> &'static str {
        match self {
            TimeScaling::Linear => "linear",
            TimeScaling::Cubic => "cubic",
            TimeScaling::Quintic => "quintic",
            TimeScaling::Trapezoidal => "trapezoidal",
        }
    }

    /// `tau = s(u)` for `u` in `[0, 1]`.
    pub fn tau(self, u: f64) -> f64 {
        match self {
            TimeScaling::Linear => u,
            TimeScaling::Cubic => u * u * (3.0 - 2.0 * u),
            TimeScaling::Quintic => u * u * u * (10.0 + u * (-15.0 + 6.0 * u)),
            TimeScaling::Trapezoidal => {
                let b = TRAPEZOIDAL_BLEND;
                let speed = 1.0 / (1.0 - b);
                if u < b {
                    speed * u * u / (2.0 * b)
                } else if u <= 1.0 - b {
                    speed * (u - b / 2.0)
                } else {
                    1.0 - speed * (1.0 - u) * (1.0 - u) / (2.0 * b)
                }
            }
        }
    }
}

impl fmt::Display for TimeScaling {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for TimeScaling {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        TimeScaling::ALL
            .into_iter()
            .find(|p| p.as_str() == s)
            .ok_or_else(|| {
                format!(
                    "unknown time profile `{s}` (expected linear, cubic, quintic or trapezoidal)"
                )
            })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn profiles_go_from_0_to_1_increasingly_with_their_end_conditions() {
        let h = 1e-6;
        for profile in TimeScaling::ALL {
            assert_eq!(profile.tau(0.0), 0.0, "{profile}");
            assert!((profile.tau(1.0) - 1.0).abs() < 1e-15, "{profile}");
            let mut last = 0.0;
            for k in 1..=1000 {
                let tau = profile.tau(k as f64 / 1000.0);
                assert!(tau > last, "{profile} at {k}");
                last = tau;
            }
            let start_speed = profile.tau(h) / h;
            let end_speed = (1.0 - profile.tau(1.0 - h)) / h;
            match profile {
                TimeScaling::Linear => assert!((start_speed - 1.0).abs() < 1e-9),
                _ => assert!(start_speed < 1e-4 && end_speed < 1e-4, "{profile}"),
            }
            // Quintic: zero acceleration at the ends too (s(h) = O(h^3)).
            if profile == TimeScaling::Quintic {
                assert!(profile.tau(h) / (h * h) < 1e-4);
            }
        }
        // Trapezoidal: continuous at the blends, constant speed 4/3 in between.
        let p = TimeScaling::Trapezoidal;
        for u in [TRAPEZOIDAL_BLEND, 1.0 - TRAPEZOIDAL_BLEND] {
            assert!((p.tau(u - 1e-12) - p.tau(u + 1e-12)).abs() < 1e-11);
        }
        assert!(((p.tau(0.6) - p.tau(0.4)) / 0.2 - 4.0 / 3.0).abs() < 1e-12);
        assert_eq!("quintic".parse::<TimeScaling>(), Ok(TimeScaling::Quintic));
        assert!(
            "sine"
                .parse::<TimeScaling>()
                .unwrap_err()
                .contains("`sine`")
        );
    }
}
