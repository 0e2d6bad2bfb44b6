//! The figures and the HTML page of a coop plan: the paper's Fig. 6 (the arms and the object at
//! 13 instants) and Fig. 7 (eps_p against time, one curve per run), the relative-orientation
//! error, each arm's joints with their limits and each arm's smallest singular value, as SVG
//! (plotters), optionally PNG (resvg, one embedded font), and `report.html`, one file that opens
//! offline with the result tables, the figures and a 3D animation (three.js, embedded). The
//! data come from [`coop::report_data`].

#![deny(missing_docs)]

mod error;
mod figures;
mod html;
mod png;

pub use error::ReportError;
pub use figures::{FIGURES, REPORT_HTML, write_report};
pub use png::rasterise;
