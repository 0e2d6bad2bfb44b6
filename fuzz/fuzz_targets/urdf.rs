//! The URDF loader and chain builder on arbitrary text, with the default chain and with a base
//! and tip taken from the first link names of the file; an accepted chain must give a finite
//! forward kinematics at q = 0.
#![no_main]

use coop_kinematics::{ArmWorkspace, ChainSelection, arm_from_urdf_str};
use libfuzzer_sys::fuzz_target;

fn check(text: &str, chain: &ChainSelection) {
    match arm_from_urdf_str(text, chain) {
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
}

/// The values of the first two `name="..."` attributes of `<link` elements, found textually.
fn first_links(text: &str) -> Vec<String> {
    text.match_indices("<link")
        .filter_map(|(i, _)| {
            let rest = &text[i..];
            let start = rest.find("name=\"")? + 6;
            let len = rest[start..].find('"')?;
            Some(rest[start..start + len].to_owned())
        })
        .take(2)
        .collect()
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    check(text, &ChainSelection::default());
    let links = first_links(text);
    if let [base, tip] = links.as_slice() {
        check(
            text,
            &ChainSelection {
                base_link: Some(base.clone()),
                tip_link: Some(tip.clone()),
            },
        );
    }
});
