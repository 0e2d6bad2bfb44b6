//! `coop report --png`: each SVG figure rasterised to a PNG beside it (issue "Pictures", point 1),
//! by resvg with one embedded font (`assets/fonts/`, DejaVu Sans), so the pixels do not depend on
//! the fonts a machine has installed.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use crate::ReportError;
use resvg::{tiny_skia, usvg};

const FONT: &[u8] = include_bytes!("../assets/fonts/DejaVuSans.ttf");
const FAMILY: &str = "DejaVu Sans";

/// The font database with the embedded font standing for every generic family.
fn fonts() -> Arc<usvg::fontdb::Database> {
    static FONTS: OnceLock<Arc<usvg::fontdb::Database>> = OnceLock::new();
    FONTS
        .get_or_init(|| {
            let mut db = usvg::fontdb::Database::new();
            db.load_font_data(FONT.to_vec());
            db.set_sans_serif_family(FAMILY);
            db.set_serif_family(FAMILY);
            db.set_monospace_family(FAMILY);
            Arc::new(db)
        })
        .clone()
}

/// Renders the SVG file `svg` to `png` (same size in pixels) and returns the PNG's bytes
/// written.
///
/// # Errors
///
/// [`ReportError::Read`], [`ReportError::Png`] or [`ReportError::File`].
pub fn rasterise(svg: &Path, png: &Path) -> Result<usize, ReportError> {
    let text = std::fs::read_to_string(svg).map_err(|source| ReportError::Read {
        path: svg.to_owned(),
        source,
    })?;
    let failed = |path: &Path, what| ReportError::Png {
        path: path.to_owned(),
        what,
    };
    let options = usvg::Options {
        font_family: FAMILY.to_owned(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(&text, &options)
        .map_err(|_| failed(svg, "not an SVG resvg can read"))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| failed(svg, "empty figure"))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let bytes = pixmap
        .encode_png()
        .map_err(|_| failed(png, "cannot encode the PNG"))?;
    let dir = png.parent().unwrap_or(Path::new("."));
    let name = png
        .file_name()
        .and_then(|n| n.to_str())
        .ok_or_else(|| failed(png, "not a file name"))?;
    coop::files::write_atomically(dir, name, &bytes)?;
    Ok(bytes.len())
}
