//! `coop report --png`: each SVG figure rasterised to a PNG beside it (issue "Pictures", point 1),
//! by resvg with one embedded font (`assets/fonts/`, DejaVu Sans), so the pixels do not depend on
//! the fonts a machine has installed.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use anyhow::Context as _;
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
pub fn rasterise(svg: &Path, png: &Path) -> anyhow::Result<usize> {
    let text =
        std::fs::read_to_string(svg).with_context(|| format!("{}: cannot read", svg.display()))?;
    let options = usvg::Options {
        font_family: FAMILY.to_owned(),
        fontdb: fonts(),
        ..usvg::Options::default()
    };
    let tree = usvg::Tree::from_str(&text, &options)
        .with_context(|| format!("{}: not an SVG resvg can read", svg.display()))?;
    let size = tree.size().to_int_size();
    let mut pixmap = tiny_skia::Pixmap::new(size.width(), size.height())
        .with_context(|| format!("{}: empty figure", svg.display()))?;
    resvg::render(&tree, tiny_skia::Transform::default(), &mut pixmap.as_mut());
    let bytes = pixmap
        .encode_png()
        .with_context(|| format!("{}: cannot encode the PNG", png.display()))?;
    let dir = png.parent().unwrap_or(Path::new("."));
    let name = png
        .file_name()
        .and_then(|n| n.to_str())
        .with_context(|| format!("{}: not a file name", png.display()))?;
    crate::plan_cmd::write_atomically(dir, name, &bytes)?;
    Ok(bytes.len())
}
