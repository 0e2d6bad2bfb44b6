//! The [`Mode`]s: how each step's differentials are formed (the crate docs compare them).

use std::fmt;
use std::str::FromStr;

/// How each step's differentials are formed (see the crate docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Mode {
    /// The paper's algorithm: differentials of the desired path.
    OpenLoop,
    /// Open loop with the explicit midpoint rule (RK2) in joint space on
    /// `dq/dtau = J_body(q)^-1 V_tool(tau)`: two Jacobian solves per step, error ~ 1/N^2.
    OpenLoopRk2,
    /// Open loop with the classical fourth-order Runge-Kutta rule on the same equation: four
    /// Jacobian solves per step, error ~ 1/N^4.
    OpenLoopRk4,
    /// Differentials from each arm's actual pose to its desired pose at the next instant.
    ClosedLoop,
    /// Closed-loop iterated to convergence at every instant. A six-joint arm starts each
    /// instant from the quadratic through its last three instants, extrapolated (a
    /// predictor-corrector scheme: one iteration then reaches the default tolerance at almost
    /// every instant from N = 400 on); if that prediction is not clearly nearer the target, or
    /// the iterations from it fail, it starts from the instant before. Damped steps and
    /// redundant arms always start from the instant before.
    Newton,
}

impl Mode {
    /// Every mode.
    pub const ALL: [Mode; 5] = [
        Mode::OpenLoop,
        Mode::OpenLoopRk2,
        Mode::OpenLoopRk4,
        Mode::ClosedLoop,
        Mode::Newton,
    ];

    /// `"open-loop"`, `"open-loop-rk2"`, `"open-loop-rk4"`, `"closed-loop"` or `"newton"`.
    pub fn as_str(self) -> &'static str {
        match self {
            Mode::OpenLoop => "open-loop",
            Mode::OpenLoopRk2 => "open-loop-rk2",
            Mode::OpenLoopRk4 => "open-loop-rk4",
            Mode::ClosedLoop => "closed-loop",
            Mode::Newton => "newton",
        }
    }

    /// The open-loop modes: no feedback from the actual poses, so errors accumulate.
    pub fn is_open_loop(self) -> bool {
        matches!(self, Mode::OpenLoop | Mode::OpenLoopRk2 | Mode::OpenLoopRk4)
    }

    /// The modes that integrate the joint rates over each segment (Runge-Kutta).
    pub(crate) fn is_runge_kutta(self) -> bool {
        matches!(self, Mode::OpenLoopRk2 | Mode::OpenLoopRk4)
    }
}

impl fmt::Display for Mode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.as_str())
    }
}

impl FromStr for Mode {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        Mode::ALL
            .into_iter()
            .find(|m| m.as_str() == s)
            .ok_or_else(|| {
                format!(
                    "unknown mode `{s}` (expected open-loop, open-loop-rk2, open-loop-rk4, \
                     closed-loop or newton)"
                )
            })
    }
}
