//! three.js in `report.html`: the vendored modules (`assets/three/`, see its SOURCE.md),
//! deflate-compressed and base64-encoded in one JSON block, a third of their size as text
//! (three.js alone would be over a megabyte of base64). The page's loader
//! (`assets/report/boot.js`) inflates them with the browser's `DecompressionStream`, gives each
//! its specifier in an import map as a `data:` URL, then starts the viewer module, which says
//! `import ... from 'three'` as three.js documents.

use std::sync::OnceLock;

use base64::Engine as _;
use base64::engine::general_purpose::STANDARD as BASE64;

use crate::ReportError;

const THREE_CORE: &str = include_str!("../assets/three/three.core.min.js");
const THREE_MODULE: &str = include_str!("../assets/three/three.module.min.js");
const ORBIT_CONTROLS: &str = include_str!("../assets/three/OrbitControls.js");

/// The vendored three.js release (assets/three/SOURCE.md).
pub const THREE_VERSION: &str = "0.185.1";

/// How `three.module.min.js` imports its core, and the bare name the import map gives it (a
/// relative specifier has no base to resolve against inside a `data:` URL).
const CORE_IMPORT: &str = "\"./three.core.min.js\"";
const CORE_SPECIFIER: &str = "three/core";

/// zlib's best ratio: the modules are packed once per process, and a smaller page loads
/// faster everywhere after.
const LEVEL: u8 = 9;

/// The JSON object `{specifier: base64 of the zlib-deflated module}` that the page's loader
/// turns into its import map. Packed once per process.
pub(crate) fn packed_modules() -> Result<&'static str, ReportError> {
    static PACKED: OnceLock<String> = OnceLock::new();
    // The one change to the vendored files (assets/three/SOURCE.md); checked so that a
    // three.js update that moves the import is caught here, not in a blank page.
    if !THREE_MODULE.contains(CORE_IMPORT) {
        return Err(ReportError::Assets(
            "the vendored three.module.min.js no longer imports its core as the import map expects",
        ));
    }
    Ok(PACKED.get_or_init(|| {
        // It imports from its core and re-exports it: both name the same module.
        let module = THREE_MODULE.replace(CORE_IMPORT, &format!("\"{CORE_SPECIFIER}\""));
        let pack = |text: &str| {
            BASE64.encode(miniz_oxide::deflate::compress_to_vec_zlib(
                text.as_bytes(),
                LEVEL,
            ))
        };
        serde_json::json!({
            CORE_SPECIFIER: pack(THREE_CORE),
            "three": pack(&module),
            "three/addons/controls/OrbitControls.js": pack(ORBIT_CONTROLS),
        })
        .to_string()
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unpacked() -> serde_json::Map<String, serde_json::Value> {
        let map: serde_json::Value = serde_json::from_str(packed_modules().unwrap()).unwrap();
        map.as_object()
            .unwrap()
            .iter()
            .map(|(name, packed)| {
                let bytes = BASE64.decode(packed.as_str().unwrap()).unwrap();
                let text = miniz_oxide::inflate::decompress_to_vec_zlib(&bytes).unwrap();
                (name.clone(), String::from_utf8(text).unwrap().into())
            })
            .collect()
    }

    #[test]
    fn the_modules_unpack_to_the_vendored_files_with_no_relative_import() {
        let modules = unpacked();
        assert_eq!(modules.len(), 3);
        assert_eq!(modules[CORE_SPECIFIER], THREE_CORE);
        assert_eq!(
            modules["three/addons/controls/OrbitControls.js"],
            ORBIT_CONTROLS
        );
        let module = modules["three"].as_str().unwrap();
        assert!(!module.contains("from\"./"));
        assert_eq!(
            module.matches("\"three/core\"").count(),
            THREE_MODULE.matches(CORE_IMPORT).count()
        );
    }

    #[test]
    fn packing_takes_three_js_under_a_third_of_a_megabyte() {
        let size = packed_modules().unwrap().len();
        let text = THREE_CORE.len() + THREE_MODULE.len() + ORBIT_CONTROLS.len();
        assert!(size < 330_000 && 2 * size < text, "{size} of {text} bytes");
    }
}
