//! The DH-table TOML loader on arbitrary text; an accepted table must give a model whose forward
//! kinematics at q = 0 is finite.
#![no_main]

use coop_kinematics::{ArmWorkspace, arm_from_dh_toml_str};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    match arm_from_dh_toml_str(text) {
        Ok(model) => {
            let mut ws = ArmWorkspace::new(&model);
            let q = vec![0.0; model.dof()];
            if let Ok(fk) = model.forward_kinematics(&mut ws, &q) {
                let p = fk.translation.vector;
                assert!(p.iter().all(|x| x.is_finite()), "non-finite FK: {p:?}");
            }
        }
        Err(e) => {
            let _ = e.to_string();
        }
    }
});
