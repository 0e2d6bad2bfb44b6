//! Sample models built into the library, read from the repository's `robots/` files at compile
//! time, for tests, examples and benches.

use crate::load::dh_table_from_toml;
use crate::model::ArmModel;

fn embedded(text: &str) -> ArmModel {
    // The embedded files are checked by this crate's tests; a failure here is a build defect.
    #[allow(clippy::expect_used)]
    dh_table_from_toml(text)
        .ok()
        .and_then(|table| table.to_model().ok())
        .expect("embedded robot file is valid")
}

/// The Staubli RX-90L of `robots/rx90l.toml` (standard DH, zero = arm straight up).
pub fn rx90l() -> ArmModel {
    embedded(RX90L_TOML)
}

/// The PUMA 560 of `robots/puma560.toml` (Corke's standard DH).
pub fn puma560() -> ArmModel {
    embedded(PUMA560_TOML)
}

/// The Franka Emika Panda of `robots/panda.urdf` (7 joints, `panda_link0` to the flange
/// `panda_link8`; Apache-2.0, see `robots/LICENSE-panda`).
pub fn panda() -> ArmModel {
    // As `embedded`: the file is checked by this crate's tests (tests/panda.rs).
    #[allow(clippy::expect_used)]
    crate::arm_from_urdf_str(PANDA_URDF, &crate::ChainSelection::default())
        .expect("embedded robot file is valid")
}

/// Text of `robots/rx90l.toml`.
pub const RX90L_TOML: &str = include_str!("../../../robots/rx90l.toml");
/// Text of `robots/puma560.toml`.
pub const PUMA560_TOML: &str = include_str!("../../../robots/puma560.toml");
/// Text of `robots/rx90l.urdf`.
pub const RX90L_URDF: &str = include_str!("../../../robots/rx90l.urdf");
/// Text of `robots/puma560.urdf`.
pub const PUMA560_URDF: &str = include_str!("../../../robots/puma560.urdf");
/// Text of `robots/panda.urdf`.
pub const PANDA_URDF: &str = include_str!("../../../robots/panda.urdf");
