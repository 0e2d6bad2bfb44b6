//! One arm on the path: its configuration at any `s` by Newton's method, and the path
//! derivatives `q'(s)`, `q''(s)` from the planner's own equation, eq. (20) per unit of `s`.
//!
//! Along an exact plan `base_from_tool(q(s))` is the arm's desired tool pose `T_d(s)`, so with
//! the body twist `xi(s) = (T_d^-1 dT_d/ds)^vee` (eq. 18 from the master's) the derivatives obey
//!
//! ```text
//! J_b(q) q' = xi,    J_b q'' = xi' - J_b' q'.
//! ```
//!
//! Both are solved in the base frame: `J_s = Ad(T) J_b` and `V_s = Ad(T) xi`, whose derivative
//! is `Ad(T) xi'` (the term `ad(V_s) V_s` vanishes). Column `k` of the spatial Jacobian, the
//! twist `zeta_k` of joint `k`, changes only with the joints before it,
//! `d zeta_k / d q_j = [zeta_j, zeta_k]` for `j < k` (Murray, Li and Sastry, "A Mathematical
//! Introduction to Robotic Manipulation", Sec. 3.4; Park, Bobrow and Ploen's product of
//! exponentials), so
//!
//! ```text
//! J_s' q' = sum_{j < k} q'_j q'_k [zeta_j, zeta_k],   [a, b] = [w_a x v_b - w_b x v_a; w_a x w_b],
//! J_s q'' = Ad(T) xi' - J_s' q'.
//! ```

use coop_kinematics::{ArmModel, ArmWorkspace, Frame};
use coop_se3::{Isometry3, Matrix6, Twist, Vector3, Vector6, adjoint, log_se3};

/// Newton's method stops when a step moves no joint by more than this (rad or m).
const NEWTON_STEP: f64 = 1e-15;
/// A pose residual (m + rad) above this after Newton's method is a miss.
const NEWTON_RESIDUAL: f64 = 1e-11;
/// Newton iterations at most.
const NEWTON_ITERATIONS: usize = 30;

/// The 6 x 6 spatial Jacobian and tool pose at `q`.
pub(crate) fn spatial_jacobian(
    model: &ArmModel,
    ws: &mut ArmWorkspace,
    q: &[f64],
) -> (Isometry3<f64>, Matrix6<f64>) {
    // The joint vector's length is checked by the caller (6 joints, JointPath::new).
    let tool = model
        .jacobian(ws, q, Frame::Spatial)
        .unwrap_or_else(|_| Isometry3::identity());
    (tool, ws.jacobian().fixed_view::<6, 6>(0, 0).into_owned())
}

/// `[a, b]` of two twists in `[v; w]` order.
fn bracket(a: &Vector6<f64>, b: &Vector6<f64>) -> Vector6<f64> {
    let (va, wa) = (a.fixed_rows::<3>(0), a.fixed_rows::<3>(3));
    let (vb, wb) = (b.fixed_rows::<3>(0), b.fixed_rows::<3>(3));
    let v: Vector3<f64> = wa.cross(&vb) - wb.cross(&va);
    let w: Vector3<f64> = wa.cross(&wb);
    Vector6::new(v.x, v.y, v.z, w.x, w.y, w.z)
}

/// `J_s' q'`, the derivative of the spatial Jacobian along `dq` applied to `dq`.
pub(crate) fn jacobian_rate_times(jacobian: &Matrix6<f64>, dq: &[f64]) -> Vector6<f64> {
    let mut sum = Vector6::zeros();
    for k in 1..6 {
        let zeta_k = jacobian.column(k).into_owned();
        for (j, &dq_j) in dq.iter().enumerate().take(k) {
            sum += bracket(&jacobian.column(j).into_owned(), &zeta_k) * (dq_j * dq[k]);
        }
    }
    sum
}

/// `q'` and `q''` at `q` for the body twist `xi` and its derivative `xi_rate` (per unit `s`), or
/// `None` where the Jacobian is singular.
pub(crate) fn derivatives(
    model: &ArmModel,
    ws: &mut ArmWorkspace,
    q: &[f64],
    xi: &Twist,
    xi_rate: &Twist,
) -> Option<([f64; 6], [f64; 6])> {
    let (tool, jacobian) = spatial_jacobian(model, ws, q);
    let lu = jacobian.lu();
    let ad = adjoint(&tool);
    let dq = lu.solve(&(ad * xi.to_vector6()))?;
    let rhs = ad * xi_rate.to_vector6() - jacobian_rate_times(&jacobian, dq.as_slice());
    let ddq = lu.solve(&rhs)?;
    let ok = dq.iter().chain(ddq.iter()).all(|v| v.is_finite());
    ok.then(|| (dq.into(), ddq.into()))
}

/// Newton's method from `q` to the tool pose `target` (in the arm's base): `q` on the path to
/// rounding, and the residual left (m + rad).
pub(crate) fn newton(
    model: &ArmModel,
    ws: &mut ArmWorkspace,
    q: &mut [f64],
    target: &Isometry3<f64>,
) -> f64 {
    let mut residual = f64::INFINITY;
    for _ in 0..NEWTON_ITERATIONS {
        let (tool, jacobian) = spatial_jacobian(model, ws, q);
        let error = log_se3(&(tool.inverse() * target));
        residual = error.v.norm() + error.w.norm();
        let Some(step) = jacobian.lu().solve(&(adjoint(&tool) * error.to_vector6())) else {
            return f64::INFINITY;
        };
        for (q, d) in q.iter_mut().zip(step.iter()) {
            *q += d;
        }
        if step.amax() <= NEWTON_STEP {
            break;
        }
    }
    residual
}

/// A residual from [`newton`] that counts as on the path.
pub(crate) fn on_path(residual: f64) -> bool {
    residual <= NEWTON_RESIDUAL
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]

    use super::*;
    use coop_kinematics::robots;
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(64))]

        /// `J_s' q'` in closed form is the central difference of the spatial Jacobian along
        /// `q'`, for the RX-90L and the PUMA 560 at random configurations.
        #[test]
        fn the_jacobian_rate_is_its_finite_difference(
            q in prop::array::uniform6(-2.0..2.0f64),
            dq in prop::array::uniform6(-1.0..1.0f64),
            puma in any::<bool>(),
        ) {
            let model = if puma { robots::puma560() } else { robots::rx90l() };
            let mut ws = ArmWorkspace::new(&model);
            let (_, jacobian) = spatial_jacobian(&model, &mut ws, &q);
            let h = 1e-6;
            let shifted = |sign: f64| {
                let q: Vec<f64> = q.iter().zip(&dq).map(|(q, d)| q + sign * h * d).collect();
                spatial_jacobian(&model, &mut ArmWorkspace::new(&model), &q).1
            };
            let rate = (shifted(1.0) - shifted(-1.0)) / (2.0 * h);
            let expected = rate * Vector6::from_column_slice(&dq);
            let got = jacobian_rate_times(&jacobian, &dq);
            prop_assert!((got - expected).norm() < 1e-7, "{got} vs {expected}");
        }
    }
}
