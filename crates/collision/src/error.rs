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
    /// A mesh file that is not where the robot file says.
    #[error(
        "mesh `{filename}` not found (tried {tried}); give the packages' directory in `package_paths` or ROS_PACKAGE_PATH"
    )]
    MeshNotFound {
        /// The file name as written.
        filename: String,
        /// The paths tried.
        tried: String,
    },
    /// A mesh file that cannot be read.
    #[error("mesh {path}: {message}")]
    MeshRead {
        /// The file.
        path: String,
        /// What went wrong.
        message: String,
    },
    /// A mesh format coop does not read.
    #[error("mesh {path}: {format} files are not read (STL and OBJ are); convert it to STL or OBJ")]
    MeshFormat {
        /// The file.
        path: String,
        /// Its extension.
        format: String,
    },
    /// The robot file's collision geometry cannot be read (the link and what is wrong).
    #[error("arm `{arm}`: its robot file's collision geometry cannot be read")]
    Geometry {
        /// The arm.
        arm: String,
        /// What is wrong.
        #[source]
        source: coop_kinematics::GeometryError,
    },
    /// A configuration given to the checker that does not fit the scene's arms.
    #[error("arm {arm}: {given} joint values given, the arm has {expected} (0: no such arm)")]
    Configuration {
        /// The arm's position in the scene.
        arm: usize,
        /// Its joints.
        expected: usize,
        /// Values given.
        given: usize,
    },
}
