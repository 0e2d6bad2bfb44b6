//! The shapes bodies are made of, in a body's own frame, with what the check needs of each: the
//! parry shape to measure distances with, and a bounding sphere for the broad phase and the
//! motion bound.

use coop_se3::{Isometry3, UnitQuaternion, Vector3};
use parry3d_f64::shape::SharedShape;

use crate::convert::{vector, vector3};
use crate::error::CollisionError;

/// A body's geometry in its own frame (metres).
#[derive(Clone, Debug, PartialEq)]
pub enum Shape {
    /// A box of full extents `size`, centred on the origin, sides along the axes.
    Box {
        /// Full extents along x, y, z.
        size: [f64; 3],
    },
    /// A sphere centred on the origin.
    Sphere {
        /// Radius.
        radius: f64,
    },
    /// A cylinder along z, centred on the origin (URDF's convention).
    Cylinder {
        /// Radius.
        radius: f64,
        /// Full length along z.
        length: f64,
    },
    /// The points within `radius` of the segment from `a` to `b`.
    Capsule {
        /// One end of the axis.
        a: Vector3<f64>,
        /// The other end.
        b: Vector3<f64>,
        /// Radius.
        radius: f64,
    },
    /// The convex hull of points (a mesh's vertices).
    ConvexHull {
        /// The points.
        points: Vec<Vector3<f64>>,
    },
    /// Everything at or below the xy plane (z <= 0): the floor, placed at its height.
    HalfSpace,
}

/// A triangle mesh: vertices, and faces as three indices into them.
pub type TriangleMesh = (Vec<Vector3<f64>>, Vec<[u32; 3]>);

/// A sphere holding every point of a shape.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundingSphere {
    /// Centre, in the shape's frame.
    pub centre: Vector3<f64>,
    /// Radius.
    pub radius: f64,
}

impl Shape {
    /// The parry shape, and the pose of parry's frame in this shape's (parry's cylinder runs
    /// along y). Errors: a size that is not positive and finite, a hull of fewer than 4 points
    /// or all in a plane.
    pub fn parry(&self, body: &str) -> Result<(SharedShape, Isometry3<f64>), CollisionError> {
        let check = |what: &'static str, value: f64| {
            if value.is_finite() && value > 0.0 {
                Ok(value)
            } else {
                Err(CollisionError::BadSize {
                    body: body.to_owned(),
                    what,
                    value,
                })
            }
        };
        let identity = Isometry3::identity();
        Ok(match self {
            Shape::Box { size } => {
                let [x, y, z] = [0, 1, 2].map(|k| check("box size", size[k]));
                (SharedShape::cuboid(x? / 2.0, y? / 2.0, z? / 2.0), identity)
            }
            Shape::Sphere { radius } => (
                SharedShape::ball(check("sphere radius", *radius)?),
                identity,
            ),
            Shape::Cylinder { radius, length } => {
                let half = check("cylinder length", *length)? / 2.0;
                let y_to_z = UnitQuaternion::from_axis_angle(
                    &Vector3::x_axis(),
                    std::f64::consts::FRAC_PI_2,
                );
                (
                    SharedShape::cylinder(half, check("cylinder radius", *radius)?),
                    Isometry3::from_parts(Default::default(), y_to_z),
                )
            }
            Shape::Capsule { a, b, radius } => {
                let radius = check("capsule radius", *radius)?;
                if !(a.iter().chain(b.iter()).all(|x| x.is_finite())) {
                    return Err(CollisionError::BadSize {
                        body: body.to_owned(),
                        what: "capsule end",
                        value: f64::NAN,
                    });
                }
                (SharedShape::capsule(vector(a), vector(b), radius), identity)
            }
            Shape::ConvexHull { points } => {
                let points: Vec<_> = points.iter().map(vector).collect();
                let hull = SharedShape::convex_hull(&points).ok_or_else(|| {
                    CollisionError::DegenerateHull {
                        body: body.to_owned(),
                        points: points.len(),
                    }
                })?;
                (hull, identity)
            }
            Shape::HalfSpace => (
                SharedShape::halfspace(parry3d_f64::math::Vector::Z),
                identity,
            ),
        })
    }

    /// The faces of a [`Shape::ConvexHull`] as the check measures it (parry's hull of its
    /// points): the hull's vertices and its triangles (indices into them, counter-clockwise
    /// seen from outside), for drawing; `None` for another shape or a hull that is degenerate
    /// (which [`Shape::parry`] refuses).
    pub fn hull_triangles(&self) -> Option<TriangleMesh> {
        let Shape::ConvexHull { points } = self else {
            return None;
        };
        let points: Vec<_> = points.iter().map(vector).collect();
        let hull = SharedShape::convex_hull(&points)?;
        let (vertices, triangles) = hull.as_convex_polyhedron()?.to_trimesh();
        Some((vertices.into_iter().map(vector3).collect(), triangles))
    }

    /// A sphere around the shape (not the smallest for every shape, always holding it; of
    /// infinite radius for a half-space).
    pub fn bounding_sphere(&self) -> BoundingSphere {
        let origin = |radius: f64| BoundingSphere {
            centre: Vector3::zeros(),
            radius,
        };
        match self {
            Shape::Box { size } => origin(Vector3::from(*size).norm() / 2.0),
            Shape::Sphere { radius } => origin(*radius),
            Shape::Cylinder { radius, length } => origin(radius.hypot(length / 2.0)),
            Shape::Capsule { a, b, radius } => BoundingSphere {
                centre: (a + b) / 2.0,
                radius: (b - a).norm() / 2.0 + radius,
            },
            Shape::ConvexHull { points } => {
                let (mut lo, mut hi) = (
                    Vector3::repeat(f64::INFINITY),
                    Vector3::repeat(f64::NEG_INFINITY),
                );
                for p in points {
                    lo = lo.inf(p);
                    hi = hi.sup(p);
                }
                let centre = (lo + hi) / 2.0;
                let radius = points
                    .iter()
                    .map(|p| (p - centre).norm())
                    .fold(0.0, f64::max);
                BoundingSphere { centre, radius }
            }
            Shape::HalfSpace => origin(f64::INFINITY),
        }
    }
}
