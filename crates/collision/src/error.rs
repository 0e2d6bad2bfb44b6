//! What the collision model refuses.

/// Geometry or a pair list that cannot be checked.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum CollisionError {
    /// A size, radius or length that is not positive and finite.
    #[error("body `{body}`: {what} = {value} (give a positive, finite number of metres)")]
    BadSize {
        /// The body's name.
        body: String,
        /// Which size.
        what: &'static str,
        /// The value given.
        value: f64,
    },
    /// A mesh whose points span no volume.
    #[error("body `{body}`: the convex hull of its {points} points has no volume")]
    DegenerateHull {
        /// The body's name.
        body: String,
        /// How many points were given.
        points: usize,
    },
    /// An allowed pair names no body of the scene.
    #[error("allow: no body is named `{name}` (bodies: {known})")]
    UnknownBody {
        /// The name given.
        name: String,
        /// Some of the names there are.
        known: String,
    },
    /// A radius list that does not match the arm's joints.
    #[error("arm `{arm}`: {given} link radii for {joints} joints")]
    RadiusCount {
        /// The arm's name.
        arm: String,
        /// Radii given.
        given: usize,
        /// The arm's joints.
        joints: usize,
    },
    /// A prismatic joint without finite limits: the motion bound needs its range.
    #[error(
        "arm `{arm}`: prismatic joint {joint} has no finite limits, which the motion bound needs"
    )]
    UnboundedPrismatic {
        /// The arm's name.
        arm: String,
        /// The joint, from 1.
        joint: usize,
    },
}
