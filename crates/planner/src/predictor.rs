//! Newton mode's predictor: each arm's joint path extrapolated through its last three instants.
//!
//! Started from `q_k`, the configuration of the instant before, whose pose is one whole segment
//! (about L / N) away from the target, one Newton iteration leaves an error of order (L / N)^2,
//! two of order (L / N)^4, which at N = 400 is still above the tolerance of 1e-12 on the paper
//! example. The joint path `q(p)` of a six-joint arm tracking a smooth motion is smooth in the progress `p`
//! (an isolated IK root, continued), so the quadratic through `q(p_k-2)`, `q(p_k-1)`, `q(p_k)`
//! predicts `q(p_k+1)` with an error of order (L / N)^3, and the corrector's first iteration
//! leaves one of order (L / N)^6: a predictor-corrector scheme of numerical continuation
//! (E. L. Allgower and K. Georg, *Introduction to Numerical Continuation Methods*, SIAM 2003),
//! with a polynomial through past points as the predictor and Newton as the corrector. Newton
//! still ends within its tolerance of the root it reached from `q_k` (the `paper_example` test
//! checks every instant against the closed-form IK); the planner drops a prediction that is not
//! clearly nearer the target than `q_k`, and restarts from `q_k` if the iterations from it fail.
//!
//! Progress, not the instant's index, is the abscissa, so slowed (damped) steps, which advance
//! by less than one segment, keep the extrapolation right.

use crate::joints::Joints;

/// The last three instants' joint values of every arm and their progress values.
#[derive(Clone, Debug)]
pub(crate) struct JointPredictor {
    /// Per arm, three slots; instant `j` (counted from the plan's start) is in slot `j % 3`.
    past: Vec<[Joints; 3]>,
    progress: [f64; 3],
    /// Instants recorded so far.
    recorded: usize,
}

impl JointPredictor {
    /// Empty, for `arms` arms.
    pub(crate) fn new(arms: usize) -> Self {
        Self {
            past: vec![[Joints::new(), Joints::new(), Joints::new()]; arms],
            progress: [0.0; 3],
            recorded: 0,
        }
    }

    /// Records an instant: every arm's joint values `q` at progress `p` (increasing from one
    /// call to the next).
    pub(crate) fn record(&mut self, p: f64, q: &[Joints]) {
        let slot = self.recorded % 3;
        self.progress[slot] = p;
        for (past, q) in self.past.iter_mut().zip(q) {
            past[slot].clone_from(q);
        }
        self.recorded += 1;
    }

    /// The Lagrange weights that extrapolate the recorded instants to progress `p`: the
    /// quadratic through the last three, the line through the only two, `None` before two
    /// instants (a constant is no prediction) or if two recorded instants share a progress.
    /// The weights go with [`JointPredictor::predict`]; they are the same for every arm.
    pub(crate) fn weights(&self, p: f64) -> Option<Weights> {
        let used = self.recorded.min(3);
        if used < 2 {
            return None;
        }
        let slots: [usize; 3] = std::array::from_fn(|j| (self.recorded - used + j) % 3);
        let x = |j: usize| self.progress[slots[j]];
        let mut w = [0.0; 3];
        for (j, wj) in w.iter_mut().enumerate().take(used) {
            let mut l = 1.0;
            for k in (0..used).filter(|&k| k != j) {
                let d = x(j) - x(k);
                if d == 0.0 {
                    return None;
                }
                l *= (p - x(k)) / d;
            }
            *wj = l;
        }
        Some(Weights { slots, w, used })
    }

    /// Arm `arm`'s predicted joint values, `sum_j w_j q(p_j)`.
    pub(crate) fn predict(&self, arm: usize, weights: &Weights) -> Joints {
        let past = &self.past[arm];
        let mut out = past[weights.slots[0]].clone();
        for o in out.iter_mut() {
            *o *= weights.w[0];
        }
        for j in 1..weights.used {
            for (o, q) in out.iter_mut().zip(&past[weights.slots[j]]) {
                *o += weights.w[j] * q;
            }
        }
        out
    }
}

/// Lagrange extrapolation weights from [`JointPredictor::weights`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct Weights {
    slots: [usize; 3],
    w: [f64; 3],
    used: usize,
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use proptest::prelude::*;

    fn joints(values: &[f64]) -> Joints {
        values.iter().copied().collect()
    }

    #[test]
    fn no_prediction_before_two_instants_then_a_line_then_a_parabola() {
        let mut p = JointPredictor::new(1);
        assert!(p.weights(1.0).is_none());
        p.record(0.0, &[joints(&[1.0, 2.0])]);
        assert!(p.weights(1.0).is_none());
        p.record(1.0, &[joints(&[2.0, 2.5])]);
        let w = p.weights(2.0).unwrap();
        assert_eq!(p.predict(0, &w).as_slice(), &[3.0, 3.0]);
        // Uniform spacing: the classical weights (1, -3, 3) on q(p) = p^2.
        p.record(2.0, &[joints(&[4.0, 0.0])]);
        let mut q = JointPredictor::new(1);
        for k in 0..3 {
            let x = f64::from(k);
            q.record(x, &[joints(&[x * x])]);
        }
        let w = q.weights(3.0).unwrap();
        assert_eq!(w.w, [1.0, -3.0, 3.0]);
        assert_eq!(q.predict(0, &w).as_slice(), &[9.0]);
        // The ring buffer keeps the last three: a fourth instant drops the first.
        q.record(3.0, &[joints(&[100.0])]);
        let w = q.weights(4.0).unwrap();
        // The parabola through (1, 1), (2, 4), (3, 100) at 4.
        assert_eq!(
            q.predict(0, &w).as_slice(),
            &[1.0 - 3.0 * 4.0 + 3.0 * 100.0]
        );
    }

    #[test]
    fn repeated_progress_gives_no_prediction() {
        let mut p = JointPredictor::new(1);
        p.record(1.0, &[joints(&[1.0])]);
        p.record(1.0, &[joints(&[1.0])]);
        assert!(p.weights(2.0).is_none());
    }

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(256))]

        /// A quadratic in p is extrapolated exactly (to rounding), whatever the spacing: the
        /// defining property of the quadratic Lagrange predictor, which is what makes its error
        /// of order h^3 on a smooth path.
        #[test]
        fn quadratics_are_extrapolated_exactly(
            c in prop::array::uniform3(-3.0f64..3.0),
            steps in prop::array::uniform3(0.05f64..1.0),
            start in -10.0f64..10.0,
        ) {
            let f = |x: f64| c[0] + c[1] * x + c[2] * x * x;
            let mut p = JointPredictor::new(2);
            let mut x = start;
            let mut recorded = Vec::new();
            for step in steps {
                p.record(x, &[joints(&[f(x)]), joints(&[-f(x), 2.0 * f(x)])]);
                recorded.push(f(x));
                x += step;
            }
            let w = p.weights(x).unwrap();
            // The rounding of the weighted sum, with room for that of the weights and of f.
            let sum: f64 = w.w.iter().zip(&recorded).map(|(w, y)| (w * y).abs()).sum();
            let bound = 1e-13 * (1.0 + sum);
            let a = p.predict(0, &w);
            let b = p.predict(1, &w);
            prop_assert!((a[0] - f(x)).abs() <= bound, "{} vs {}", a[0], f(x));
            prop_assert!((b[0] + f(x)).abs() <= bound);
            prop_assert!((b[1] - 2.0 * f(x)).abs() <= 2.0 * bound);
        }
    }
}
