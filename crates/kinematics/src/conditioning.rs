//! [`Conditioning`]: the singular values of an arm's body Jacobian and the measures built on
//! them.

use coop_se3::Matrix6;
use nalgebra::{Matrix6xX, SVD};

use crate::fk::JointVectorError;
use crate::jacobian::Frame;
use crate::model::ArmModel;
use crate::workspace::ArmWorkspace;

impl ArmModel {
    /// Conditioning of the arm at `q`: the singular values of the body Jacobian.
    pub fn conditioning(
        &self,
        ws: &mut ArmWorkspace,
        q: &[f64],
    ) -> Result<Conditioning, JointVectorError> {
        self.jacobian(ws, q, Frame::Body)?;
        Ok(Conditioning::of(&ws.jacobian))
    }
}

/// Singular values of a 6 x n Jacobian and the measures built on them.
///
/// The singular values of the body and spatial Jacobians differ (the linear rows depend on the
/// reference point); [`ArmModel::conditioning`] uses the body Jacobian, the one the planner
/// inverts. Lengths and angles are mixed with a length scale of 1 m.
#[derive(Clone, Debug, PartialEq)]
pub struct Conditioning {
    /// Singular values, largest first (`min(6, n)` of them).
    pub singular_values: Vec<f64>,
}

impl Conditioning {
    /// Singular values of `jacobian`.
    pub fn of(jacobian: &Matrix6xX<f64>) -> Self {
        let mut singular_values: Vec<f64> = SVD::new(jacobian.clone(), false, false)
            .singular_values
            .iter()
            .copied()
            .collect();
        singular_values.sort_by(|a, b| b.total_cmp(a));
        Self { singular_values }
    }

    /// Singular values of a square 6 x 6 Jacobian.
    pub fn of_square(jacobian: &Matrix6<f64>) -> Self {
        let mut singular_values: Vec<f64> = jacobian.singular_values().iter().copied().collect();
        singular_values.sort_by(|a, b| b.total_cmp(a));
        Self { singular_values }
    }

    /// The smallest singular value (0 when fewer than 6 joints).
    pub fn sigma_min(&self) -> f64 {
        if self.singular_values.len() < 6 {
            0.0
        } else {
            self.singular_values[5]
        }
    }

    /// Yoshikawa's manipulability `sqrt(det(J J^T))`, the product of the singular values (0 when
    /// fewer than 6 joints).
    pub fn manipulability(&self) -> f64 {
        if self.singular_values.len() < 6 {
            0.0
        } else {
            self.singular_values.iter().product()
        }
    }

    /// Condition number `sigma_max / sigma_min` (infinite at a singularity).
    pub fn condition_number(&self) -> f64 {
        let min = self.sigma_min();
        if min == 0.0 {
            f64::INFINITY
        } else {
            self.singular_values[0] / min
        }
    }
}
