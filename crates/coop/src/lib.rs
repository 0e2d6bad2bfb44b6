#![doc = include_str!("../../../README.md")]
#![deny(missing_docs)]

pub use coop_kinematics as kinematics;
pub use coop_se3 as se3;

pub use coop_grasp as grasp;
pub use coop_metrics as metrics;
pub use coop_planner as planner;

pub mod batch;
pub mod generate;
pub mod layout;
pub mod task;
