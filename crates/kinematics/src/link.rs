//! The fixed transforms of a chain in the form the hot loop multiplies: [`Affine`] frames and
//! [`Link`] transforms, with the product that moves a joint frame by its joint variable.

use coop_se3::{Isometry3, Matrix3, Vector3};

use crate::joint::JointKind;

/// A rigid transform `[R t; 0 1]` as its four columns `R e_0, R e_1, R e_2, t`: the form the
/// hot loop multiplies, entry by entry (a 3x3 product is cheaper than quaternion algebra and
/// exact to rounding).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Affine {
    pub(crate) columns: [Column; 4],
}

/// A column of [`Affine`].
pub(crate) type Column = [f64; 3];

impl Affine {
    pub(crate) const IDENTITY: Affine = Affine {
        columns: [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [0.0, 0.0, 0.0],
        ],
    };

    pub(crate) fn from_isometry(pose: &Isometry3<f64>) -> Self {
        let r = pose.rotation.to_rotation_matrix().into_inner();
        let t = pose.translation.vector;
        let column = |v: Vector3<f64>| [v.x, v.y, v.z];
        Self {
            columns: [
                column(r.column(0).into_owned()),
                column(r.column(1).into_owned()),
                column(r.column(2).into_owned()),
                column(t),
            ],
        }
    }

    pub(crate) fn to_isometry(self) -> Isometry3<f64> {
        Isometry3::from_parts(
            self.origin().into(),
            coop_se3::UnitQuaternion::from_rotation_matrix(
                &coop_se3::Rotation3::from_matrix_unchecked(self.rotation()),
            ),
        )
    }

    /// The rotation `R`.
    #[inline(always)]
    pub(crate) fn rotation(&self) -> Matrix3<f64> {
        Matrix3::from_fn(|i, j| self.columns[j][i])
    }

    /// Column `j` of the rotation (`j < 3`): axis `j` of the frame.
    #[inline(always)]
    pub(crate) fn axis(&self, j: usize) -> Vector3<f64> {
        let c = &self.columns[j];
        Vector3::new(c[0], c[1], c[2])
    }

    /// The translation `t`: the frame's origin.
    #[inline(always)]
    pub(crate) fn origin(&self) -> Vector3<f64> {
        self.axis(3)
    }

    /// `self * other` (the general product the hot loop's [`Link`] forms are checked against).
    #[cfg(test)]
    pub(crate) fn compose(&self, other: &Affine) -> Affine {
        let r = self.rotation();
        let rr = r * other.rotation();
        let t = self.origin() + r * other.origin();
        let column = |v: Vector3<f64>| [v.x, v.y, v.z];
        Affine {
            columns: [
                column(rr.column(0).into_owned()),
                column(rr.column(1).into_owned()),
                column(rr.column(2).into_owned()),
                column(t),
            ],
        }
    }
}

/// `a x + b y`, entry by entry.
#[inline(always)]
fn combine(a: Column, x: f64, b: Column, y: f64) -> Column {
    [
        a[0] * x + b[0] * y,
        a[1] * x + b[1] * y,
        a[2] * x + b[2] * y,
    ]
}

/// `a x + b y + c z` (the product of the matrix `[a b c]` with `(x, y, z)`).
#[inline(always)]
fn combine3(a: Column, x: f64, b: Column, y: f64, c: Column, z: f64) -> Column {
    [
        a[0] * x + b[0] * y + c[0] * z,
        a[1] * x + b[1] * y + c[1] * z,
        a[2] * x + b[2] * y + c[2] * z,
    ]
}

/// `v s`.
#[inline(always)]
fn scaled(v: Column, s: f64) -> Column {
    [v[0] * s, v[1] * s, v[2] * s]
}

/// `a + b`.
#[inline(always)]
fn sum(a: Column, b: Column) -> Column {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// The rotation of a fixed link transform, in the form the hot loop multiplies fastest.
///
/// DH tables with twists and offsets in {0, +-90, 180} degrees (nearly every industrial arm) give
/// link rotations whose columns are signed coordinate axes; right-multiplying a frame by such a
/// matrix only picks and negates the frame's columns, which is exact. Every other rotation takes
/// the general product.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) enum LinkRotation {
    /// Column `j` of the matrix is `sign[j] e_{P[j]}`, where `P` is the permutation `perm` (see
    /// [`Permutation`]) and `sign[j]` is 1 or -1.
    Axes {
        /// Which axis each column is.
        perm: Permutation,
        /// The sign of each column.
        sign: [f64; 3],
    },
    /// Any other rotation, by columns.
    General([Column; 3]),
}

/// The six permutations of three columns, `[p0, p1, p2]` as `Pabc`: column `j` of `M P` is
/// column `p_j` of `M`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Permutation {
    P012,
    P021,
    P102,
    P120,
    P201,
    P210,
}

impl Permutation {
    fn from_columns(p: [usize; 3]) -> Option<Self> {
        Some(match p {
            [0, 1, 2] => Self::P012,
            [0, 2, 1] => Self::P021,
            [1, 0, 2] => Self::P102,
            [1, 2, 0] => Self::P120,
            [2, 0, 1] => Self::P201,
            [2, 1, 0] => Self::P210,
            _ => return None,
        })
    }

    /// The columns `[c0, c1, c2]` in this order.
    #[inline(always)]
    fn pick(self, [c0, c1, c2]: [Column; 3]) -> [Column; 3] {
        match self {
            Self::P012 => [c0, c1, c2],
            Self::P021 => [c0, c2, c1],
            Self::P102 => [c1, c0, c2],
            Self::P120 => [c1, c2, c0],
            Self::P201 => [c2, c0, c1],
            Self::P210 => [c2, c1, c0],
        }
    }
}

impl LinkRotation {
    /// Largest distance of an entry from 0 or +-1 for the matrix to count as a signed
    /// permutation. A rotation built from quarter turns through a quaternion misses its exact
    /// entries by a few ulps (`cos(pi/4)^2 - sin(pi/4)^2 = 2.2e-16`); those are rounding
    /// errors, and the exact matrix is the one the model means.
    const AXIS_TOLERANCE: f64 = 8.0 * f64::EPSILON;

    /// The form of `r`; a signed permutation up to [`Self::AXIS_TOLERANCE`] becomes
    /// [`LinkRotation::Axes`].
    pub(crate) fn of(r: &Matrix3<f64>) -> Self {
        let column = |j: usize| [r[(0, j)], r[(1, j)], r[(2, j)]];
        let general = Self::General([column(0), column(1), column(2)]);
        let mut perm = [0usize; 3];
        let mut sign = [1.0; 3];
        for j in 0..3 {
            let mut axis = None;
            for i in 0..3 {
                let x = r[(i, j)];
                if x.abs() <= Self::AXIS_TOLERANCE {
                    continue;
                }
                if (x.abs() - 1.0).abs() <= Self::AXIS_TOLERANCE && axis.is_none() {
                    axis = Some(i);
                    sign[j] = x.signum();
                } else {
                    return general;
                }
            }
            match axis {
                Some(i) => perm[j] = i,
                None => return general,
            }
        }
        match Permutation::from_columns(perm) {
            Some(perm) => Self::Axes { perm, sign },
            None => general,
        }
    }

    /// The matrix this rotation multiplies by (exact signed axes for [`LinkRotation::Axes`]).
    #[cfg(test)]
    pub(crate) fn matrix(&self) -> Matrix3<f64> {
        let columns = match *self {
            Self::Axes { perm, sign } => {
                let [a, b, c, _] = Affine::IDENTITY.columns;
                let [a, b, c] = perm.pick([a, b, c]);
                [scaled(a, sign[0]), scaled(b, sign[1]), scaled(c, sign[2])]
            }
            Self::General(columns) => columns,
        };
        Matrix3::from_fn(|i, j| columns[j][i])
    }
}

/// A fixed link transform in hot-loop form: its rotation ([`LinkRotation`]) and translation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Link {
    pub(crate) rotation: LinkRotation,
    pub(crate) t: Column,
}

impl Link {
    pub(crate) fn from_isometry(pose: &Isometry3<f64>) -> Self {
        let affine = Affine::from_isometry(pose);
        Self {
            rotation: LinkRotation::of(&affine.rotation()),
            t: affine.columns[3],
        }
    }

    /// The transform as an [`Affine`] (with the exact axes of a signed permutation).
    #[cfg(test)]
    pub(crate) fn to_affine(self) -> Affine {
        let r = self.rotation.matrix();
        let column = |j: usize| [r[(0, j)], r[(1, j)], r[(2, j)]];
        Affine {
            columns: [column(0), column(1), column(2), self.t],
        }
    }

    /// `t + R f`, the origin of `frame * self`: the offset first, so the chain through `t` is a
    /// single add per link.
    #[inline(always)]
    fn origin_after(&self, [x, y, z, t]: [Column; 4]) -> Column {
        sum(t, combine3(x, self.t[0], y, self.t[1], z, self.t[2]))
    }

    /// `frame * self`.
    #[inline(always)]
    pub(crate) fn after(&self, frame: &Affine) -> Affine {
        let [x, y, z, _] = frame.columns;
        let t = self.origin_after(frame.columns);
        let [a, b, c] = match self.rotation {
            LinkRotation::Axes { perm, sign } => {
                let [a, b, c] = perm.pick([x, y, z]);
                [scaled(a, sign[0]), scaled(b, sign[1]), scaled(c, sign[2])]
            }
            LinkRotation::General([m0, m1, m2]) => [
                combine3(x, m0[0], y, m0[1], z, m0[2]),
                combine3(x, m1[0], y, m1[1], z, m1[2]),
                combine3(x, m2[0], y, m2[1], z, m2[2]),
            ],
        };
        Affine {
            columns: [a, b, c, t],
        }
    }

    /// The frame of joint `kind` at joint value `q`: `frame * self * Rz(q)` for a revolute joint
    /// (with `(s, c) = (sin q, cos q)`), `frame * self * Tz(q)` for a prismatic one.
    #[inline(always)]
    pub(crate) fn joint_frame(
        &self,
        frame: &Affine,
        kind: JointKind,
        q: f64,
        (s, c): (f64, f64),
    ) -> Affine {
        match kind {
            JointKind::Revolute => self.after_then_rz(frame, s, c),
            JointKind::Prismatic => {
                let mut moved = self.after(frame);
                let [_, _, z, t] = &mut moved.columns;
                for (t, z) in t.iter_mut().zip(z.iter()) {
                    *t += z * q;
                }
                moved
            }
        }
    }

    /// `frame * self * Rz(q)` with `(sin q, cos q) = (s, c)`: the frame of a revolute joint.
    #[inline(always)]
    pub(crate) fn after_then_rz(&self, frame: &Affine, s: f64, c: f64) -> Affine {
        let [x, y, z, _] = frame.columns;
        let t = self.origin_after(frame.columns);
        let [a, b, c3] = match self.rotation {
            LinkRotation::Axes { perm, sign } => {
                // Columns a, b, c3 of `frame * self` up to their signs, which go into the sine
                // and cosine (off the dependency chain): `[A c + B s, B c - A s, C]` with
                // `A = sign_0 a`, `B = sign_1 b`, `C = sign_2 c3`. Exact: only signs change.
                let [a, b, c3] = perm.pick([x, y, z]);
                let (ca, sa) = (c * sign[0], s * sign[0]);
                let (cb, sb) = (c * sign[1], s * sign[1]);
                [
                    combine(a, ca, b, sb),
                    combine(b, cb, a, -sa),
                    scaled(c3, sign[2]),
                ]
            }
            LinkRotation::General([m0, m1, m2]) => {
                // `self * Rz(q)` first (it does not depend on the frame), then one 3x3 product.
                let n0 = combine(m0, c, m1, s);
                let n1 = combine(m1, c, m0, -s);
                [
                    combine3(x, n0[0], y, n0[1], z, n0[2]),
                    combine3(x, n1[0], y, n1[1], z, n1[2]),
                    combine3(x, m2[0], y, m2[1], z, m2[2]),
                ]
            }
        };
        Affine {
            columns: [a, b, c3, t],
        }
    }
}

#[cfg(test)]
mod tests {
    use coop_se3::{Isometry3, Translation3, UnitQuaternion, Vector3};

    use super::{Affine, Link, LinkRotation};

    /// Test poses from the workspace's seeded generator.
    struct Rng(coop_testkit::SplitMix64);

    impl Rng {
        fn new(seed: u64) -> Self {
            Self(coop_testkit::SplitMix64::new(seed))
        }

        fn next(&mut self) -> f64 {
            self.0.next_f64()
        }

        fn pose(&mut self) -> Isometry3<f64> {
            let mut v =
                || Vector3::new(self.next(), self.next(), self.next()) * 2.0 - Vector3::repeat(1.0);
            Isometry3::from_parts(
                Translation3::from(v()),
                UnitQuaternion::from_scaled_axis(v() * 3.0),
            )
        }
    }

    fn rz(s: f64, c: f64) -> Affine {
        Affine {
            columns: [[c, s, 0.0], [-s, c, 0.0], [0.0, 0.0, 1.0], [0.0; 3]],
        }
    }

    fn max_difference(a: &Affine, b: &Affine) -> f64 {
        a.columns
            .iter()
            .flatten()
            .zip(b.columns.iter().flatten())
            .map(|(x, y)| (x - y).abs())
            .fold(0.0, f64::max)
    }

    /// Every rotation made of quarter turns about the axes: the 24 signed permutations of
    /// determinant 1, as quaternions (so with the rounding a model built from a DH table has).
    fn quarter_turn_rotations() -> Vec<UnitQuaternion<f64>> {
        let quarter = std::f64::consts::FRAC_PI_2;
        let mut all = Vec::new();
        for i in 0..4 {
            for j in 0..4 {
                for k in 0..4 {
                    let r = UnitQuaternion::from_axis_angle(&Vector3::z_axis(), quarter * i as f64)
                        * UnitQuaternion::from_axis_angle(&Vector3::x_axis(), quarter * j as f64)
                        * UnitQuaternion::from_axis_angle(&Vector3::y_axis(), quarter * k as f64);
                    all.push(r);
                }
            }
        }
        all
    }

    #[test]
    fn quarter_turns_become_signed_axes_and_other_rotations_stay_general() {
        for r in quarter_turn_rotations() {
            let link = Link::from_isometry(&Isometry3::from_parts(Translation3::identity(), r));
            let LinkRotation::Axes { .. } = link.rotation else {
                panic!("{r:?} is a quarter-turn rotation");
            };
            // The exact matrix differs from the quaternion's by rounding only.
            let exact = link.rotation.matrix();
            assert!((exact - r.to_rotation_matrix().into_inner()).amax() < 1e-15);
            assert!((exact.determinant() - 1.0).abs() == 0.0);
        }
        let mut rng = Rng::new(7);
        for _ in 0..100 {
            let link = Link::from_isometry(&rng.pose());
            assert!(matches!(link.rotation, LinkRotation::General(_)));
        }
        // A quarter turn off by 1e-9 rad is not a signed permutation.
        let almost =
            UnitQuaternion::from_axis_angle(&Vector3::x_axis(), std::f64::consts::FRAC_PI_2 + 1e-9);
        let link = Link::from_isometry(&Isometry3::from_parts(Translation3::identity(), almost));
        assert!(matches!(link.rotation, LinkRotation::General(_)));
    }

    #[test]
    fn the_hot_loop_products_equal_the_general_product_to_rounding() {
        let mut rng = Rng::new(11);
        let mut links: Vec<Link> = (0..50).map(|_| Link::from_isometry(&rng.pose())).collect();
        for r in quarter_turn_rotations() {
            let pose = Isometry3::from_parts(rng.pose().translation, r);
            links.push(Link::from_isometry(&pose));
        }
        for link in &links {
            for _ in 0..20 {
                let frame = Affine::from_isometry(&rng.pose());
                let q = (rng.next() - 0.5) * 10.0;
                let (s, c) = q.sin_cos();
                let fixed = link.to_affine();
                let want = frame.compose(&fixed);
                assert!(max_difference(&link.after(&frame), &want) < 1e-15);
                let want = want.compose(&rz(s, c));
                let got = link.after_then_rz(&frame, s, c);
                assert!(max_difference(&got, &want) < 1e-15);
            }
        }
    }

    #[test]
    fn signed_axes_only_move_and_negate_columns() {
        // Exact: with the signs folded into sine and cosine, a quarter-turn link changes no
        // digit of the general product with the exact signed permutation matrix.
        let mut rng = Rng::new(5);
        for r in quarter_turn_rotations() {
            let link = Link::from_isometry(&Isometry3::from_parts(Translation3::identity(), r));
            let frame = Affine::from_isometry(&rng.pose());
            let got = link.after(&frame);
            let want = frame.rotation() * link.rotation.matrix();
            assert_eq!(got.rotation(), want);
        }
    }
}
