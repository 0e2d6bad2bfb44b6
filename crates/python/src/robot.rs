//! `coop.Robot`: one arm's model from a robot file, with forward kinematics, Jacobians and IK.

use std::path::PathBuf;

use coop::kinematics::ik::{Branch, IkError, IkSettings, SphericalWristIk};
use coop::kinematics::{
    ArmModel, ArmWorkspace, ChainSelection, Frame, RobotFileErrorKind, load_robot,
};
use coop::se3::{Isometry3, Matrix4, isometry_from_matrix4};
use numpy::{PyArray1, PyArray2, PyArrayMethods};
use pyo3::prelude::*;

use crate::errors::{KinematicsError, RobotError, raise};

/// One arm's kinematic model, from a robot file: a DH table (TOML) or a URDF chain.
#[pyclass(module = "coop", name = "Robot", frozen)]
pub struct PyRobot {
    model: ArmModel,
}

#[pymethods]
impl PyRobot {
    /// Loads a robot file (docs/robots.md).
    ///
    /// Parameters
    /// ----------
    /// path : str or os.PathLike
    ///     A DH table (.toml) or a URDF file (.urdf).
    /// base_link, tip_link : str, optional
    ///     For a URDF file: the chain's first and last links (needed when it has several roots
    ///     or leaves).
    ///
    /// Raises
    /// ------
    /// RobotError
    ///     The file cannot be read or is not a valid robot; the message names the file and the
    ///     field, joint or link, as `coop robot` prints it.
    #[staticmethod]
    #[pyo3(signature = (path, base_link = None, tip_link = None))]
    fn load(path: PathBuf, base_link: Option<String>, tip_link: Option<String>) -> PyResult<Self> {
        let chain = ChainSelection {
            base_link,
            tip_link,
        };
        load_robot(&path, &chain)
            .map(|model| PyRobot { model })
            .map_err(|e| {
                // The library names the field; here it is a parameter (the command names its
                // option in the same place).
                let parameter = match e.kind {
                    RobotFileErrorKind::SeveralRoots { .. } => Some("base_link"),
                    RobotFileErrorKind::SeveralLeaves { .. } => Some("tip_link"),
                    _ => None,
                };
                match parameter {
                    Some(p) => RobotError::new_err(format!("{e}; in Python: {p}=LINK")),
                    None => raise::<RobotError>(&e),
                }
            })
    }

    /// The model's name.
    #[getter]
    fn name(&self) -> String {
        self.model.name().to_owned()
    }

    /// The number of joints n.
    #[getter]
    fn dof(&self) -> usize {
        self.model.dof()
    }

    /// The joints' names, base to tip.
    #[getter]
    fn joint_names(&self) -> Vec<String> {
        self.model.joints().iter().map(|j| j.name.clone()).collect()
    }

    /// Forward kinematics: the tool pose in the base frame, `base_from_tool`.
    ///
    /// Parameters
    /// ----------
    /// q : sequence of float, length n
    ///     Joint values (rad; m for prismatic joints).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     The homogeneous 4x4 matrix [R t; 0 1] (t in m), float64.
    ///
    /// Raises
    /// ------
    /// KinematicsError
    ///     q has the wrong length or a non-finite value.
    fn fk<'py>(&self, py: Python<'py>, q: Vec<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let mut ws = ArmWorkspace::new(&self.model);
        let pose = self
            .model
            .forward_kinematics(&mut ws, &q)
            .map_err(|e| raise::<KinematicsError>(&e))?;
        matrix4(py, &pose)
    }

    /// The Jacobian at q: columns per joint, rows [v; w] (the twist's linear part first).
    ///
    /// Parameters
    /// ----------
    /// q : sequence of float, length n
    ///     Joint values (rad; m for prismatic joints).
    /// frame : str, default "body"
    ///     "body" (the tool frame, what the planner's eq. 20 uses), "spatial" (the base frame,
    ///     left perturbation) or "base-aligned" (the tool origin, base axes).
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     6 x n, float64: v in m/s and w in rad/s per unit joint rate.
    ///
    /// Raises
    /// ------
    /// KinematicsError
    ///     q has the wrong length or a non-finite value, or frame is unknown.
    #[pyo3(signature = (q, frame = "body"))]
    fn jacobian<'py>(
        &self,
        py: Python<'py>,
        q: Vec<f64>,
        frame: &str,
    ) -> PyResult<Bound<'py, PyArray2<f64>>> {
        let frame = match frame {
            "body" => Frame::Body,
            "spatial" => Frame::Spatial,
            "base-aligned" => Frame::BaseAligned,
            other => {
                return Err(KinematicsError::new_err(format!(
                    "frame: unknown frame `{other}` (expected body, spatial or base-aligned)"
                )));
            }
        };
        let mut ws = ArmWorkspace::new(&self.model);
        self.model
            .jacobian(&mut ws, &q, frame)
            .map_err(|e| raise::<KinematicsError>(&e))?;
        let j = ws.jacobian();
        let rows: Vec<f64> = (0..6)
            .flat_map(|r| (0..j.ncols()).map(move |c| j[(r, c)]))
            .collect();
        PyArray1::from_vec(py, rows).reshape([6, j.ncols()])
    }

    /// Inverse kinematics, as `coop ik`: for an arm with a spherical wrist, the closed-form
    /// solution of `branch`, or the one within the joint limits nearest to `near`; otherwise
    /// numeric IK from `near`.
    ///
    /// Parameters
    /// ----------
    /// pose : array_like, 4x4
    ///     The target `base_from_tool`, a rigid homogeneous matrix (m).
    /// branch : str, optional
    ///     A closed-form branch, e.g. "right-up-noflip" (shoulder left/right, elbow up/down,
    ///     wrist flip/noflip).
    /// near : sequence of float, optional
    ///     The reference configuration (rad; default q = 0): the nearest solution is chosen,
    ///     and at a shoulder or wrist singularity the free joint takes its value; the seed of
    ///     the numeric IK.
    ///
    /// Returns
    /// -------
    /// numpy.ndarray
    ///     q, shape (n,), float64 (rad; m for prismatic joints).
    ///
    /// Raises
    /// ------
    /// KinematicsError
    ///     The pose is not rigid, the target is out of reach, no solution is within the limits,
    ///     the branch is unknown or not available for the arm, or numeric IK did not converge.
    #[pyo3(signature = (pose, branch = None, near = None))]
    fn ik<'py>(
        &self,
        py: Python<'py>,
        pose: [[f64; 4]; 4],
        branch: Option<&str>,
        near: Option<Vec<f64>>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let m = Matrix4::from_fn(|r, c| pose[r][c]);
        let target = isometry_from_matrix4(&m)
            .map_err(|e| KinematicsError::new_err(format!("pose: {e}")))?;
        let reference = near.unwrap_or_else(|| vec![0.0; self.model.dof()]);
        self.model
            .check_joint_vector(&reference)
            .map_err(|e| KinematicsError::new_err(format!("near: {e}")))?;
        let q = self
            .solve(&target, branch, reference)
            .map_err(|e| match e {
                Solve::Message(m) => KinematicsError::new_err(m),
                Solve::Ik(e) => raise::<KinematicsError>(&e),
            })?;
        Ok(PyArray1::from_vec(py, q))
    }

    fn __repr__(&self) -> String {
        format!(
            "<coop.Robot {}, {} joints>",
            self.model.name(),
            self.model.dof()
        )
    }
}

/// Why IK gave no solution: the kinematics' error, or words of our own.
enum Solve {
    Ik(IkError),
    Message(String),
}

impl From<IkError> for Solve {
    fn from(e: IkError) -> Solve {
        Solve::Ik(e)
    }
}

impl PyRobot {
    /// The IK solution of [`PyRobot::ik`], with `coop ik`'s choice of closed form or numeric.
    fn solve(
        &self,
        target: &Isometry3<f64>,
        branch: Option<&str>,
        reference: Vec<f64>,
    ) -> Result<Vec<f64>, Solve> {
        match SphericalWristIk::new(&self.model) {
            Ok(solver) => Ok(match branch {
                Some(name) => {
                    let branch: Branch = name
                        .parse()
                        .map_err(|e| Solve::Message(format!("branch {name}: {e}")))?;
                    solver.solve_branch(target, branch)?.q.to_vec()
                }
                None => solver.solve_nearest(target, &reference)?.q.to_vec(),
            }),
            Err(IkError::NotApplicable { reason }) => {
                if branch.is_some() {
                    return Err(Solve::Message(format!(
                        "{}: no closed form for this arm ({reason}); leave branch out to use \
                         numeric IK",
                        self.model.name()
                    )));
                }
                let mut ws = ArmWorkspace::new(&self.model);
                let mut q = reference;
                match self
                    .model
                    .solve_ik(&mut ws, target, &mut q, &IkSettings::default())
                {
                    Ok(_) => Ok(q),
                    Err(IkError::NotConverged {
                        best,
                        residual,
                        iterations,
                    }) => Err(Solve::Message(format!(
                        "numeric IK did not converge after {iterations} iterations; best \
                         estimate q = {best:?} (residual {residual:.3e})"
                    ))),
                    Err(e) => Err(e.into()),
                }
            }
            Err(e) => Err(e.into()),
        }
    }
}

/// A pose as a 4x4 numpy array, row by row.
fn matrix4<'py>(py: Python<'py>, pose: &Isometry3<f64>) -> PyResult<Bound<'py, PyArray2<f64>>> {
    let m = pose.to_homogeneous();
    let rows: Vec<f64> = (0..4)
        .flat_map(|r| (0..4).map(move |c| m[(r, c)]))
        .collect();
    PyArray1::from_vec(py, rows).reshape([4, 4])
}
