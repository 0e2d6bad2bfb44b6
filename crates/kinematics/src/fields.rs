//! Checks of single fields shared by the robot-file parser (`robots/*.toml`) and the task-file
//! parser of the `coop` crate: a quantity given as `name` or as `name_deg` (never both), finite
//! numbers, and `rpy`/`rpy_deg` triples.
//!
//! The checks return a [`FieldError`], neutral about the file format: it names the field and
//! says what is wrong, and each parser maps it into its own error type (a robot file's
//! [`RobotFileErrorKind::Field`](crate::RobotFileErrorKind::Field), a task file's field error
//! with its arm), keeping its own wording where the two formats differ.
//!
//! ```
//! use coop_kinematics::fields::{self, FieldError};
//!
//! let alpha = fields::one_of("joints[0]", "alpha", None, Some(90.0), 1.0).unwrap().unwrap();
//! assert_eq!(alpha.field, "joints[0].alpha_deg");
//! assert_eq!(alpha.value, 90f64.to_radians());
//! let both = fields::one_of("joints[0]", "alpha", Some(1.0), Some(90.0), 1.0).unwrap_err();
//! assert!(matches!(both, FieldError::BothUnits { .. }));
//! assert_eq!(both.to_string(), "joints[0].alpha: give either `alpha` or `alpha_deg`, not both");
//! ```

use std::f64::consts::TAU;

/// A field that cannot be used: which field, and what is wrong with it.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum FieldError {
    /// Both `name` and `name_deg` are given.
    #[error("{at}.{name}: give either `{name}` or `{name}_deg`, not both")]
    BothUnits {
        /// The table the two fields are in, e.g. `joints[2]` or `motion`.
        at: String,
        /// The field's name without the `_deg` suffix, e.g. `alpha`.
        name: String,
    },
    /// Neither `name` nor `name_deg` is given, and one is needed.
    #[error("{at}.{name}: missing: give `{name}` (radians) or `{name}_deg`")]
    Missing {
        /// The table the field belongs in.
        at: String,
        /// The field's name without the `_deg` suffix.
        name: String,
    },
    /// A number is NaN or infinite.
    #[error("{field}: {value} is not a finite number")]
    NotFinite {
        /// The field, with its index for an entry of an array (`base.xyz[1]`).
        field: String,
        /// The value as read (after any unit conversion).
        value: f64,
    },
    /// An angle in a radian field is more than a full turn: in practice degrees typed into the
    /// radian field, which would silently give a wrong pose or joint.
    #[error(
        "{field}: {value} rad is more than a full turn: were degrees meant? Write `{name}_deg` \
         for degrees; `{name}` is in radians"
    )]
    FullTurn {
        /// The field, with its index for an entry of an array (`base.rpy[2]`).
        field: String,
        /// The field's name without index or `_deg` suffix (`rpy`, `alpha`).
        name: String,
        /// The value (rad).
        value: f64,
    },
}

impl FieldError {
    /// The field at fault, e.g. `joints[2].alpha` or `arms[1].base.rpy[2]`.
    pub fn field(&self) -> String {
        match self {
            FieldError::BothUnits { at, name } | FieldError::Missing { at, name } => {
                format!("{at}.{name}")
            }
            FieldError::NotFinite { field, .. } | FieldError::FullTurn { field, .. } => {
                field.clone()
            }
        }
    }

    /// What is wrong with the field, without the field's name.
    pub fn message(&self) -> String {
        let text = self.to_string();
        let prefix = self.field().len() + 2; // "{field}: "
        text[prefix..].to_owned()
    }
}

/// A value read from one of two fields, with the field it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldValue<T> {
    /// The value in the base unit (radians for an angle).
    pub value: T,
    /// The field it was read from: `at.name` or `at.name_deg`.
    pub field: String,
}

/// The quantity of `at.name` (in its own unit, times `scale`) or of `at.name_deg` (degrees,
/// converted to radians), never both; `None` when neither is given. The value is not checked
/// for finiteness: see [`finite`].
pub fn one_of(
    at: &str,
    name: &str,
    plain: Option<f64>,
    degrees: Option<f64>,
    scale: f64,
) -> Result<Option<FieldValue<f64>>, FieldError> {
    match (plain, degrees) {
        (Some(_), Some(_)) => Err(both_units(at, name)),
        (Some(v), None) => Ok(Some(FieldValue {
            value: v * scale,
            field: format!("{at}.{name}"),
        })),
        (None, Some(v)) => Ok(Some(FieldValue {
            value: v.to_radians(),
            field: format!("{at}.{name}_deg"),
        })),
        (None, None) => Ok(None),
    }
}

/// The angle triple of `at.rpy` (radians) or of `at.rpy_deg` (converted to radians), each entry
/// finite; never both; `None` when neither is given.
pub fn rpy(
    at: &str,
    radians: Option<[f64; 3]>,
    degrees: Option<[f64; 3]>,
) -> Result<Option<FieldValue<[f64; 3]>>, FieldError> {
    let (values, field) = match (radians, degrees) {
        (Some(_), Some(_)) => return Err(both_units(at, "rpy")),
        (Some(r), None) => (r, format!("{at}.rpy")),
        (None, Some(r)) => (r.map(f64::to_radians), format!("{at}.rpy_deg")),
        (None, None) => return Ok(None),
    };
    let value = finite3(&field, values)?;
    Ok(Some(FieldValue { value, field }))
}

/// `value`, if it is finite.
pub fn finite(field: &str, value: f64) -> Result<f64, FieldError> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(FieldError::NotFinite {
            field: field.to_owned(),
            value,
        })
    }
}

/// `values`, if every entry is finite; an error names the entry (`field[i]`).
pub fn finite3(field: &str, values: [f64; 3]) -> Result<[f64; 3], FieldError> {
    for (i, v) in values.iter().enumerate() {
        finite(&format!("{field}[{i}]"), *v)?;
    }
    Ok(values)
}

/// `value` (rad), if it is at most a full turn in magnitude: a larger angle in a radian field is
/// in practice degrees typed into it. `name` is the field's name without index, for the advice
/// to write `name_deg`.
pub fn within_a_turn(field: &str, name: &str, value: f64) -> Result<f64, FieldError> {
    if value.abs() > TAU {
        Err(FieldError::FullTurn {
            field: field.to_owned(),
            name: name.to_owned(),
            value,
        })
    } else {
        Ok(value)
    }
}

fn both_units(at: &str, name: &str) -> FieldError {
    FieldError::BothUnits {
        at: at.to_owned(),
        name: name.to_owned(),
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)] // tests fail loudly on purpose

    use super::*;

    #[test]
    fn one_of_reads_either_unit_and_names_its_field() {
        let plain = one_of("joints[1]", "d", Some(2.0), None, 1e-3)
            .unwrap()
            .unwrap();
        assert_eq!(plain.value, 2.0 * 1e-3);
        assert_eq!(plain.field, "joints[1].d");
        let deg = one_of("motion", "angle", None, Some(10.0), 1.0)
            .unwrap()
            .unwrap();
        assert_eq!(deg.value, 10f64.to_radians());
        assert_eq!(deg.field, "motion.angle_deg");
        assert_eq!(one_of("motion", "angle", None, None, 1.0).unwrap(), None);
    }

    #[test]
    fn errors_name_the_field_and_say_what_is_wrong() {
        let both = one_of("joints[0]", "theta", Some(0.0), Some(0.0), 1.0).unwrap_err();
        assert_eq!(both.field(), "joints[0].theta");
        assert_eq!(
            both.message(),
            "give either `theta` or `theta_deg`, not both"
        );
        let nan = finite3("base.xyz", [0.0, f64::NAN, 0.0]).unwrap_err();
        assert_eq!(nan.field(), "base.xyz[1]");
        assert_eq!(nan.message(), "NaN is not a finite number");
        let missing = FieldError::Missing {
            at: "joints[3]".into(),
            name: "alpha".into(),
        };
        assert_eq!(
            missing.to_string(),
            "joints[3].alpha: missing: give `alpha` (radians) or `alpha_deg`"
        );
    }

    #[test]
    fn rpy_reads_radians_or_degrees_and_checks_every_entry() {
        let r = rpy("tool", None, Some([0.0, 90.0, 0.0])).unwrap().unwrap();
        assert_eq!(r.value, [0.0, 90f64.to_radians(), 0.0]);
        assert_eq!(r.field, "tool.rpy_deg");
        assert_eq!(rpy("tool", None, None).unwrap(), None);
        let both = rpy("tool", Some([0.0; 3]), Some([0.0; 3])).unwrap_err();
        assert_eq!(
            both.to_string(),
            "tool.rpy: give either `rpy` or `rpy_deg`, not both"
        );
        let inf = rpy("base", Some([0.0, 0.0, f64::INFINITY]), None).unwrap_err();
        assert_eq!(inf.to_string(), "base.rpy[2]: inf is not a finite number");
    }

    #[test]
    fn a_radian_field_beyond_a_full_turn_asks_whether_degrees_were_meant() {
        assert_eq!(within_a_turn("base.rpy[0]", "rpy", -TAU).unwrap(), -TAU);
        let e = within_a_turn("base.rpy[2]", "rpy", 90.0).unwrap_err();
        assert_eq!(
            e.to_string(),
            "base.rpy[2]: 90 rad is more than a full turn: were degrees meant? Write `rpy_deg` \
             for degrees; `rpy` is in radians"
        );
        assert_eq!(
            e.message().split(':').next(),
            Some("90 rad is more than a full turn")
        );
    }
}
