//! Algebraic laws of SE(3) as property tests (issue: foundation, acceptance "SE(3) laws").
//!
//! Case counts follow `PROPTEST_CASES` (default 256 here), so CI stays quick.

#![allow(clippy::unwrap_used)] // tests fail loudly on purpose

use approx::assert_relative_eq;
use coop_se3::{
    MotionDecomposition, Twist, adjoint, exp_se3, exp_so3, log_se3, log_so3, transform_twist,
};
use nalgebra::{Isometry3, Matrix4, Unit, Vector3};
use proptest::prelude::*;
use std::f64::consts::PI;

fn config() -> ProptestConfig {
    ProptestConfig {
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

fn vector3(scale: f64) -> impl Strategy<Value = Vector3<f64>> {
    (-scale..scale, -scale..scale, -scale..scale).prop_map(|(x, y, z)| Vector3::new(x, y, z))
}

fn unit_axis() -> impl Strategy<Value = Unit<Vector3<f64>>> {
    vector3(1.0)
        .prop_filter("axis too short", |v| v.norm() > 1e-3)
        .prop_map(Unit::new_normalize)
}

/// Rotation angles that stress the degenerate ends: exactly 0, within 1e-9 of 0 and of pi,
/// exactly pi, and generic angles.
fn angle() -> impl Strategy<Value = f64> {
    prop_oneof![
        Just(0.0),
        (0.0..1e-9f64),
        (PI - 1e-9..PI),
        Just(PI),
        (0.0..PI),
    ]
}

fn pose() -> impl Strategy<Value = Isometry3<f64>> {
    (vector3(2.0), unit_axis(), angle()).prop_map(|(t, axis, angle)| {
        Isometry3::from_parts(
            t.into(),
            nalgebra::UnitQuaternion::from_axis_angle(&axis, angle),
        )
    })
}

fn twist_below_pi() -> impl Strategy<Value = Twist> {
    (
        vector3(2.0),
        unit_axis(),
        prop_oneof![(0.0..1e-9f64), (0.0..PI - 1e-6)],
    )
        .prop_map(|(v, axis, angle)| Twist::new(v, axis.into_inner() * angle))
}

fn assert_pose_eq(a: &Isometry3<f64>, b: &Isometry3<f64>, tol: f64) {
    assert_relative_eq!(a.to_homogeneous(), b.to_homogeneous(), epsilon = tol);
}

proptest! {
    #![proptest_config(config())]

    #[test]
    fn exp_of_log_is_identity(t in pose()) {
        assert_pose_eq(&exp_se3(&log_se3(&t)), &t, 1e-12);
    }

    #[test]
    fn so3_exp_of_log_is_identity(t in pose()) {
        let r = t.rotation.to_rotation_matrix();
        assert_relative_eq!(exp_so3(&log_so3(&r)).into_inner(), r.into_inner(), epsilon = 1e-14);
        prop_assert!(log_so3(&r).norm() <= PI + 1e-15);
    }

    #[test]
    fn log_of_exp_is_identity_below_pi(xi in twist_below_pi()) {
        let back = log_se3(&exp_se3(&xi));
        // near pi - 1e-6 the log loses ~ eps / (pi - theta) relative precision in the axis.
        assert_relative_eq!(back.to_vector6(), xi.to_vector6(), epsilon = 1e-8, max_relative = 1e-8);
    }

    #[test]
    fn hat_vee_round_trip(v in vector3(3.0), w in vector3(3.0)) {
        let xi = Twist::new(v, w);
        prop_assert_eq!(Twist::vee(&xi.hat()), xi);
    }

    #[test]
    fn exp_matches_matrix_exponential_series(xi in twist_below_pi()) {
        // Independent check of exp_se3: the power series of the 4x4 matrix hat(xi), scaled and
        // squared so that the series converges fast.
        let m = xi.hat() / 1024.0;
        let mut term = Matrix4::identity();
        let mut sum = Matrix4::identity();
        for k in 1..20 {
            term = term * m / k as f64;
            sum += term;
        }
        for _ in 0..10 {
            sum = sum * sum;
        }
        assert_relative_eq!(exp_se3(&xi).to_homogeneous(), sum, epsilon = 1e-10);
    }

    #[test]
    fn adjoint_is_a_homomorphism(a in pose(), b in pose()) {
        assert_relative_eq!(adjoint(&(a * b)), adjoint(&a) * adjoint(&b), epsilon = 1e-12);
    }

    #[test]
    fn conjugated_exp_is_exp_of_adjoint(t in pose(), xi in twist_below_pi()) {
        let lhs = t * exp_se3(&xi) * t.inverse();
        let rhs = exp_se3(&Twist::from_vector6(&(adjoint(&t) * xi.to_vector6())));
        assert_pose_eq(&lhs, &rhs, 1e-11);
        let fast = transform_twist(&t, &xi).to_vector6();
        assert_relative_eq!(fast, adjoint(&t) * xi.to_vector6(), epsilon = 1e-13);
    }

    #[test]
    fn motion_starts_at_identity_and_ends_at_target(initial in pose(), relative in pose()) {
        let target = initial * relative;
        let motion = MotionDecomposition::between(&initial, &target);
        assert_pose_eq(&motion.at(0.0), &Isometry3::identity(), 0.0);
        assert_pose_eq(&(initial * motion.at(1.0)), &target, 1e-12);
        prop_assert!((0.0..=PI).contains(&motion.angle));
        assert_relative_eq!(motion.axis.norm(), 1.0, epsilon = 1e-15);
    }

    #[test]
    fn decomposition_round_trip(t in vector3(2.0), axis in unit_axis(), phi in angle()) {
        // Build M from (p, r, phi), decompose it and check the parts, including the signs at pi.
        let m = Isometry3::from_parts(t.into(), nalgebra::UnitQuaternion::from_axis_angle(&axis, phi));
        let d = MotionDecomposition::from_relative(&m);
        assert_relative_eq!(d.translation, t, epsilon = 1e-15);
        assert_relative_eq!(d.angle, phi, epsilon = 1e-12);
        if phi > 1e-6 && phi < PI - 1e-6 {
            assert_relative_eq!(d.axis.into_inner(), axis.into_inner(), epsilon = 1e-9);
        } else if phi >= PI - 1e-6 {
            // the axis is r or -r; both give the same end frame.
            assert_relative_eq!(d.axis.dot(&axis).abs(), 1.0, epsilon = 1e-9);
        }
        assert_pose_eq(&d.total(), &m, 1e-12);
    }

    #[test]
    fn motion_is_eq_9_componentwise(axis in unit_axis(), phi in (0.0..PI), t in vector3(1.0), tau in 0.0..1.0f64) {
        // eq. (9) written out entry by entry, with v() = 1 - cos().
        let m = Isometry3::from_parts(t.into(), nalgebra::UnitQuaternion::from_axis_angle(&axis, phi));
        let d = MotionDecomposition::from_relative(&m);
        let (r, a) = (d.axis, tau * d.angle);
        let (s, c) = a.sin_cos();
        let v = 1.0 - c;
        #[rustfmt::skip]
        let expected = Matrix4::new(
            r.x * r.x * v + c,       r.x * r.y * v - r.z * s, r.z * r.x * v + r.y * s, tau * t.x,
            r.x * r.y * v + r.z * s, r.y * r.y * v + c,       r.y * r.z * v - r.x * s, tau * t.y,
            r.x * r.z * v - r.y * s, r.y * r.z * v + r.x * s, r.z * r.z * v + c,       tau * t.z,
            0.0, 0.0, 0.0, 1.0,
        );
        assert_relative_eq!(d.at(tau).to_homogeneous(), expected, epsilon = 1e-14);
    }

    #[test]
    fn decomposition_matches_paper_formula_away_from_degenerate_angles(initial in pose(), axis in unit_axis(), phi in 0.05..(PI - 0.05), p in vector3(1.0)) {
        // eq. (12a-c) as printed (with the misprinted first component of 12c corrected).
        let relative = Isometry3::from_parts(p.into(), nalgebra::UnitQuaternion::from_axis_angle(&axis, phi));
        let final_pose = initial * relative;
        let r0 = initial.rotation.to_rotation_matrix().into_inner();
        let rf = final_pose.rotation.to_rotation_matrix().into_inner();
        let (n0, o0, a0) = (r0.column(0), r0.column(1), r0.column(2));
        let (nf, of, af) = (rf.column(0), rf.column(1), rf.column(2));
        let dp = final_pose.translation.vector - initial.translation.vector;
        let p_paper = Vector3::new(n0.dot(&dp), o0.dot(&dp), a0.dot(&dp));
        let phi_paper = (0.5 * (n0.dot(&nf) + o0.dot(&of) + a0.dot(&af) - 1.0)).acos();
        let r_paper = Vector3::new(a0.dot(&of) - o0.dot(&af), n0.dot(&af) - a0.dot(&nf), o0.dot(&nf) - n0.dot(&of));
        let d = MotionDecomposition::between(&initial, &final_pose);
        assert_relative_eq!(d.translation, p_paper, epsilon = 1e-12);
        assert_relative_eq!(d.angle, phi_paper, epsilon = 1e-9);
        assert_relative_eq!(d.axis.into_inner(), r_paper / (2.0 * phi_paper.sin()), epsilon = 1e-9);
    }
}

#[test]
fn body_and_spatial_perturbations_are_related_by_the_adjoint() {
    // T exp(xi_body) = exp(Ad(T) xi_body) T : the crate-level convention.
    let t = Isometry3::new(Vector3::new(0.4, -0.2, 1.1), Vector3::new(0.3, 0.5, -0.7));
    let xi_body = Twist::new(
        Vector3::new(0.01, 0.02, -0.03),
        Vector3::new(0.002, -0.001, 0.004),
    );
    let xi_spatial = transform_twist(&t, &xi_body);
    assert_pose_eq(&(t * exp_se3(&xi_body)), &(exp_se3(&xi_spatial) * t), 1e-15);
}

#[test]
fn decomposition_at_exactly_pi_picks_a_positive_largest_component() {
    let m = Isometry3::from_parts(
        Vector3::zeros().into(),
        nalgebra::UnitQuaternion::from_axis_angle(&Vector3::y_axis(), PI),
    );
    let d = MotionDecomposition::from_relative(&m);
    assert_relative_eq!(d.angle, PI, epsilon = 1e-15);
    assert_relative_eq!(d.axis.into_inner(), Vector3::y(), epsilon = 1e-15);
    let m_neg = Isometry3::from_parts(
        Vector3::zeros().into(),
        nalgebra::UnitQuaternion::from_axis_angle(&(-Vector3::y_axis()), PI),
    );
    assert_relative_eq!(
        MotionDecomposition::from_relative(&m_neg).axis.into_inner(),
        Vector3::y(),
        epsilon = 1e-15
    );
}

#[test]
fn decomposition_at_zero_angle_is_pure_translation() {
    let m = Isometry3::translation(0.1, 0.2, 0.3);
    let d = MotionDecomposition::from_relative(&m);
    assert_eq!(d.angle, 0.0);
    assert_pose_eq(&d.at(0.5), &Isometry3::translation(0.05, 0.1, 0.15), 1e-16);
}

#[test]
fn the_body_velocity_of_eq_9_is_the_derivative_of_m() {
    // M(tau)^-1 M(tau + h) = exp(h V(tau) + O(h^2)): central differences of the log agree with
    // V(tau) to O(h^2).
    let initial = Isometry3::new(Vector3::new(0.9, 0.1, 0.2), Vector3::new(0.1, -0.2, 0.3));
    let final_ = Isometry3::new(Vector3::new(1.1, -0.3, 0.6), Vector3::new(0.8, 0.4, -0.5));
    let m = coop_se3::MotionDecomposition::between(&initial, &final_);
    let h = 1e-5;
    for tau in [0.0, 0.3, 0.77, 1.0] {
        let forward = coop_se3::log_se3(&(m.at(tau).inverse() * m.at(tau + h)));
        let backward = coop_se3::log_se3(&(m.at(tau).inverse() * m.at(tau - h)));
        let numeric = (forward.to_vector6() - backward.to_vector6()) / (2.0 * h);
        let analytic = m.body_velocity(tau).to_vector6();
        assert!(
            (numeric - analytic).norm() < 1e-8,
            "tau {tau}: {numeric} vs {analytic}"
        );
    }
}
