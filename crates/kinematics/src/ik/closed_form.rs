//! Closed-form inverse kinematics of 6R arms with a spherical wrist, by the product of
//! exponentials and the Paden-Kahan subproblems: the solves of [`SphericalWristIk`] (every
//! branch, one branch, the nearest solution within the limits).
//!
//! See [`SphericalWristIk`] for the method, the conditions an arm must meet and the definition of
//! the eight solution branches.

use std::f64::consts::TAU;

use coop_se3::{Isometry3, Matrix6, Vector3, log_se3};

use super::IkError;
use super::branch::{Branch, BranchSolution, Singularity, wrist_label};
use super::geometry::{LABEL_MARGIN, SphericalWristIk};
use super::subproblems::{subproblem1, subproblem2, wrap_pi};
use crate::jacobian::Frame;
use crate::linalg::solve6;
use crate::workspace::ArmWorkspace;

/// Relative tolerance on reach: a target this far (relative to the arm's size) beyond the
/// workspace boundary is still solved, at the boundary, with its true residual.
const REACH_TOL: f64 = 1e-9;
/// Below this (relative) distance of the wrist centre from axis 1, or angle between axis 6 and
/// axis 4, the arm is taken as singular and joint 1 (joint 4) is set to its hint instead of to an
/// angle made of rounding noise. Doing so costs a residual of at most about twice this.
const SINGULAR_TOL: f64 = 1e-11;
/// Residual above which the closed-form result is polished by Newton steps.
const POLISH_ABOVE: f64 = 1e-12;

/// Joints whose value is free at a singularity: taken from a reference when there is one.
#[derive(Clone, Copy, Debug, Default)]
struct Hints {
    q1: f64,
    q4: f64,
}

impl SphericalWristIk<'_> {
    /// Every solution for `base_from_tool` (up to 8, one per branch, in the order of
    /// [`Branch::ALL`]), whether within the joint limits or not ([`BranchSolution::within_limits`]).
    ///
    /// Errors: [`IkError::NonFiniteTarget`], or [`IkError::Unreachable`] when no configuration
    /// reaches the target (the reason gives the distances).
    pub fn solve(&self, base_from_tool: &Isometry3<f64>) -> Result<Vec<BranchSolution>, IkError> {
        self.solve_with(base_from_tool, Hints::default(), None)
    }

    /// The solution of one branch, within the joint limits or not.
    ///
    /// Errors as [`solve`](Self::solve), and [`IkError::NoSolution`] when the target is reachable
    /// but not in this branch (at a singularity, where it coincides with another branch, or on an
    /// arm whose geometry leaves out some branches).
    pub fn solve_branch(
        &self,
        base_from_tool: &Isometry3<f64>,
        branch: Branch,
    ) -> Result<BranchSolution, IkError> {
        let mut solutions = self.solve_with(base_from_tool, Hints::default(), Some(branch))?;
        match solutions.pop() {
            Some(solution) => Ok(solution),
            None => {
                let found: Vec<String> = self
                    .solve(base_from_tool)?
                    .iter()
                    .map(|s| s.branch.to_string())
                    .collect();
                Err(IkError::NoSolution {
                    reason: format!(
                        "in branch {branch}: the target is reached only in branches {}",
                        found.join(", ")
                    ),
                })
            }
        }
    }

    /// The solution within the joint limits nearest to `q_reference` (Euclidean joint distance),
    /// each angle shifted by the multiple of `2 pi` that brings it closest to the reference while
    /// inside its limits. At a singularity the free joint (1 or 4) takes the reference's value.
    ///
    /// Errors as [`solve`](Self::solve), [`IkError::JointVector`] for a reference that is not 6
    /// finite values, and [`IkError::NoSolution`] when every solution is outside the limits.
    pub fn solve_nearest(
        &self,
        base_from_tool: &Isometry3<f64>,
        q_reference: &[f64],
    ) -> Result<BranchSolution, IkError> {
        self.model.check_joint_vector(q_reference)?;
        let hints = Hints {
            q1: q_reference[0],
            q4: q_reference[3],
        };
        let solutions = self.solve_with(base_from_tool, hints, None)?;
        let count = solutions.len();
        let mut best: Option<(f64, BranchSolution)> = None;
        for solution in solutions {
            let mut q = solution.q;
            let mut fits = true;
            for ((qk, joint), &reference) in q.iter_mut().zip(self.model.joints()).zip(q_reference)
            {
                let limits = &joint.limits;
                // The shift of 2 pi k nearest to the reference, then the nearest inside the limits.
                let base = *qk + TAU * ((reference - *qk) / TAU).round();
                let candidate = [0.0, TAU, -TAU, 2.0 * TAU, -2.0 * TAU]
                    .iter()
                    .map(|shift| base + shift)
                    .filter(|x| limits.contains(*x))
                    .min_by(|a, b| (a - reference).abs().total_cmp(&(b - reference).abs()));
                match candidate {
                    Some(x) => *qk = x,
                    None => {
                        fits = false;
                        break;
                    }
                }
            }
            if !fits {
                continue;
            }
            let distance = q
                .iter()
                .zip(q_reference)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>();
            if best.as_ref().is_none_or(|(d, _)| distance < *d) {
                best = Some((
                    distance,
                    BranchSolution {
                        q,
                        within_limits: true,
                        ..solution
                    },
                ));
            }
        }
        match best {
            Some((_, solution)) => Ok(solution),
            None => Err(IkError::NoSolution {
                reason: format!("within the joint limits: all {count} solutions are outside them"),
            }),
        }
    }

    /// The solutions of `solve`, or with `only` those of that branch (none or one): a solution's
    /// label is read off its raw configuration (wrapped into the limits) before the residual,
    /// the costly part, is measured ([`finish`](Self::finish) keeps the label), so the other
    /// branches cost only their subproblems.
    fn solve_with(
        &self,
        base_from_tool: &Isometry3<f64>,
        hints: Hints,
        only: Option<Branch>,
    ) -> Result<Vec<BranchSolution>, IkError> {
        let finite = base_from_tool
            .translation
            .vector
            .iter()
            .all(|x| x.is_finite())
            && base_from_tool.rotation.coords.iter().all(|x| x.is_finite());
        if !finite {
            return Err(IkError::NonFiniteTarget);
        }
        let raw = self.raw_solutions(base_from_tool, hints, only)?;

        let mut ws = ArmWorkspace::new(self.model);
        let mut solutions: Vec<BranchSolution> = Vec::with_capacity(raw.len());
        for (mut q, singular) in raw {
            self.wrap_into_limits(&mut q);
            let branch = self.branch_of(&q);
            if only.is_some_and(|wanted| wanted != branch) {
                continue;
            }
            // A free joint set to its hint is not polished: Newton would move it.
            let polish = !(singular.shoulder || singular.wrist);
            let mut solution = self.finish(&mut ws, base_from_tool, q, branch, polish);
            solution.singular = singular;
            match solutions.iter_mut().find(|s| s.branch == solution.branch) {
                // Two solutions with one label: they coincide (a singularity); keep the better.
                Some(existing) => {
                    if solution.residual < existing.residual {
                        *existing = solution;
                    }
                }
                None => solutions.push(solution),
            }
        }
        solutions.sort_by_key(|s| s.branch.index());
        Ok(solutions)
    }

    /// The unwrapped subproblem solutions (up to 8), each with the singularities it lies at (a
    /// free joint set to its hint at a shoulder or wrist singularity). With `only`, the solutions whose
    /// label clearly differs are left out as soon as it is known (the shoulder and elbow labels
    /// after step 3, the wrist label after step 4), so that the wrist of the other branches is
    /// not solved; "clearly" is a margin far above the rounding by which
    /// [`branch_of`](Self::branch_of) of the wrapped solution can differ, so the solutions kept
    /// include every one that [`solve_with`](Self::solve_with) would label `only`. When that
    /// leaves none, the result is empty, not an error.
    fn raw_solutions(
        &self,
        target: &Isometry3<f64>,
        hints: Hints,
        only: Option<Branch>,
    ) -> Result<Vec<([f64; 6], Singularity)>, IkError> {
        let [a1, a2, a3, a4, a5, a6] = &self.axes;
        let s = self.shoulder;
        let scale = self.length_scale;

        // T M^-1.
        let target_r = target.rotation.to_rotation_matrix().into_inner();
        let tm_r = target_r * self.home_r.transpose();
        let tm_t = target.translation.vector - tm_r * self.home_t;
        let wrist_target = tm_r * self.wrist + tm_t;
        let v = wrist_target - s;
        let distance = v.norm();

        let (q3s, elbow_singular) = self.elbow_angles(&wrist_target, distance)?;
        let reach_tol = REACH_TOL * scale;

        let mut raw = Vec::with_capacity(8);
        // Whether `only` left out a solution (then no solution left is no error here: the
        // caller tells apart an unreachable target from a missing branch).
        let mut pruned = false;
        let mut shortfall = f64::INFINITY;
        let mut orientation_shortfall = f64::INFINITY;
        let on_axis1 = a1.distance_to(&wrist_target) <= SINGULAR_TOL * scale;
        for q3 in q3s {
            // Step 3, subproblem 2 on axes 1 and 2 through s.
            let u = a3.apply(q3, &self.wrist) - s;
            let slack = 2.0 * reach_tol * u.norm().max(distance);
            let shoulder = match subproblem2(&a1.w, &a2.w, &u, &v, slack) {
                Ok(sp2) => sp2,
                Err(miss) => {
                    shortfall = shortfall.min(miss);
                    continue;
                }
            };
            let r3 = a3.rotation(q3);
            for (q1, q2) in shoulder.solutions {
                let q1 = if on_axis1 { hints.q1 } else { q1 };
                let r2 = a2.rotation(q2);
                if let Some(wanted) = only
                    && self.clearly_not_arm_branch(&r2, &u, wanted)
                {
                    pruned = true;
                    continue;
                }
                // Step 4: the wrist rotation R = (R1 R2 R3)^T (T M^-1).
                let r123 = a1.rotation(q1) * r2 * r3;
                let r = r123.transpose() * tm_r;
                let v6 = r * a6.w;
                let wrist = match subproblem2(&a4.w, &a5.w, &a6.w, &v6, 2.0 * REACH_TOL) {
                    Ok(sp2) => sp2,
                    Err(miss) => {
                        orientation_shortfall = orientation_shortfall.min(miss);
                        continue;
                    }
                };
                let singular = v6.cross(&a4.w).norm() <= SINGULAR_TOL;
                for (q4, q5) in wrist.solutions {
                    let (q4, q5) = if singular {
                        let z = a4.rotation(hints.q4).transpose() * v6;
                        (hints.q4, subproblem1(&a5.w, &a6.w, &z))
                    } else {
                        (q4, q5)
                    };
                    if let Some(wanted) = only {
                        let value = (q5 - self.q5_straight).sin();
                        if value.abs() > LABEL_MARGIN && wrist_label(value) != wanted.wrist {
                            pruned = true;
                            continue;
                        }
                    }
                    let r6 = (a4.rotation(q4) * a5.rotation(q5)).transpose() * r;
                    let q6 = subproblem1(&a6.w, &self.normal6, &(r6 * self.normal6));
                    let flags = Singularity {
                        shoulder: on_axis1,
                        elbow: elbow_singular,
                        wrist: singular,
                    };
                    raw.push(([q1, q2, q3, q4, q5, q6], flags));
                }
            }
        }
        if raw.is_empty() && !pruned {
            return Err(IkError::Unreachable {
                reason: unreachable_reason(&wrist_target, q3s, shortfall, orientation_shortfall),
            });
        }
        Ok(raw)
    }

    /// Step 2 of the method: subproblem 3 on axis 3, the two `q3` that put the wrist centre at
    /// `distance` from the shoulder point, and whether that distance is at the boundary of what
    /// joint 3 gives (they coincide), or [`IkError::Unreachable`] when joint 3 cannot.
    fn elbow_angles(
        &self,
        wrist_target: &Vector3<f64>,
        distance: f64,
    ) -> Result<([f64; 2], bool), IkError> {
        let a3 = &self.axes[2];
        let s = self.shoulder;
        // |R3(q3)(c - p3) + p3 - s| = distance.
        let w3 = a3.w;
        let cp = self.wrist - a3.p;
        let sp = s - a3.p;
        let u3 = cp - w3 * w3.dot(&cp);
        let v3 = sp - w3 * w3.dot(&sp);
        let h = w3.dot(&(self.wrist - s));
        let (ru, rv) = (u3.norm(), v3.norm());
        let d_min = (h * h + (ru - rv) * (ru - rv)).sqrt();
        let d_max = (h * h + (ru + rv) * (ru + rv)).sqrt();
        let reach_tol = REACH_TOL * self.length_scale;
        if distance > d_max + reach_tol || distance < d_min - reach_tol {
            return Err(IkError::Unreachable {
                reason: format!(
                    "the wrist centre would be at ({:.4}, {:.4}, {:.4}), {distance:.6} m from the \
                     shoulder point; joint 3 only gives distances from {d_min:.6} to {d_max:.6} m",
                    wrist_target.x, wrist_target.y, wrist_target.z
                ),
            });
        }
        let planar2 = (distance * distance - h * h).max(0.0);
        let cos_phi = ((ru * ru + rv * rv - planar2) / (2.0 * ru * rv)).clamp(-1.0, 1.0);
        let phi = cos_phi.acos();
        let theta0 = f64::atan2(w3.dot(&u3.cross(&v3)), u3.dot(&v3));
        let boundary =
            (distance - d_max).abs() <= reach_tol || (distance - d_min).abs() <= reach_tol;
        Ok(([theta0 - phi, theta0 + phi], boundary))
    }

    /// Measures (and if needed and allowed, polishes) one raw solution, wrapped into the limits,
    /// of label `branch` (its [`branch_of`](Self::branch_of)). A polishing step that would change
    /// the label is refused: that only happens within rounding of a singularity, where two
    /// branches meet, and the label must stay the one [`solve_branch`](Self::solve_branch)
    /// picked the raw solution by. So the returned `q` has label `branch`, and its residual is
    /// that of `q` as returned (wrapped).
    fn finish(
        &self,
        ws: &mut ArmWorkspace,
        target: &Isometry3<f64>,
        wrapped: [f64; 6],
        branch: Branch,
        polish: bool,
    ) -> BranchSolution {
        let mut q = wrapped;
        let mut residual = self.residual(ws, &q, target);
        let mut steps = 0;
        while polish && residual > POLISH_ABOVE && steps < 2 {
            steps += 1;
            let Some(mut trial) = self.newton_step(ws, &q, target) else {
                break;
            };
            self.wrap_into_limits(&mut trial);
            let trial_residual = self.residual(ws, &trial, target);
            if trial_residual < residual && self.branch_of(&trial) == branch {
                q = trial;
                residual = trial_residual;
            } else {
                break;
            }
        }
        BranchSolution {
            q,
            branch,
            residual,
            within_limits: self.model.within_limits(&q),
            singular: Singularity::default(),
        }
    }

    fn wrap_into_limits(&self, q: &mut [f64; 6]) {
        for (qk, joint) in q.iter_mut().zip(self.model.joints()) {
            let wrapped = wrap_pi(*qk);
            *qk = [0.0, TAU, -TAU, 2.0 * TAU, -2.0 * TAU]
                .iter()
                .map(|shift| wrapped + shift)
                .find(|x| joint.limits.contains(*x))
                .unwrap_or(wrapped);
        }
    }

    fn residual(&self, ws: &mut ArmWorkspace, q: &[f64; 6], target: &Isometry3<f64>) -> f64 {
        // q is 6 finite angles (from atan2), so the model's checks pass.
        self.model
            .pose_residual(ws, q, target)
            .unwrap_or(f64::INFINITY)
    }

    /// `q + J_body^-1 log(T(q)^-1 target)`, or `None` at a singular Jacobian.
    fn newton_step(
        &self,
        ws: &mut ArmWorkspace,
        q: &[f64; 6],
        target: &Isometry3<f64>,
    ) -> Option<[f64; 6]> {
        let reached = self.model.jacobian(ws, q, Frame::Body).ok()?;
        let error = log_se3(&(reached.inverse() * target)).to_vector6();
        let j: Matrix6<f64> = ws.jacobian().fixed_columns::<6>(0).into_owned();
        let dq = solve6(&j, &error).ok()?;
        let mut next = *q;
        for (qk, d) in next.iter_mut().zip(dq.iter()) {
            *qk += d;
        }
        next.iter().all(|x| x.is_finite()).then_some(next)
    }
}

/// Why no subproblem solution reaches the target, when joint 3 could: joints 1 and 2 miss the
/// wrist centre (by `shortfall`), or the wrist misses the tool's direction.
fn unreachable_reason(
    wrist_target: &Vector3<f64>,
    q3s: [f64; 2],
    shortfall: f64,
    orientation_shortfall: f64,
) -> String {
    if shortfall.is_finite() {
        format!(
            "joints 1 and 2 cannot bring the wrist centre to ({:.4}, {:.4}, {:.4}) with \
             either elbow solution (q3 = {:.6} or {:.6} rad); it misses by {shortfall:.3e} m",
            wrist_target.x, wrist_target.y, wrist_target.z, q3s[0], q3s[1]
        )
    } else {
        format!(
            "the wrist cannot turn axis 6 to the target direction (misses by \
             {orientation_shortfall:.3e} rad)"
        )
    }
}
