//! Splicing the generated section into `docs/performance.md`, between its two marker lines.

use std::error::Error;
use std::fmt;
use std::fmt::Write as _;
use std::path::Path;

/// The line the generated section starts after.
pub const BEGIN: &str = "<!-- sweep:begin -->";
/// The line the generated section ends before.
pub const END: &str = "<!-- sweep:end -->";

/// A document whose markers do not delimit a section.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpliceError {
    /// Only one of [`BEGIN`] and [`END`] is in the document.
    OneMarker,
    /// [`END`] comes before [`BEGIN`].
    MarkersOutOfOrder,
}

impl fmt::Display for SpliceError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SpliceError::OneMarker => {
                write!(f, "only one of the markers `{BEGIN}` and `{END}` is there")
            }
            SpliceError::MarkersOutOfOrder => {
                write!(f, "the marker `{END}` comes before `{BEGIN}`")
            }
        }
    }
}

impl Error for SpliceError {}

/// `text` with what is between its markers replaced by `section`, or with the markers and
/// `section` appended under a heading when it has neither.
pub fn splice(text: &str, section: &str) -> Result<String, SpliceError> {
    match (text.find(BEGIN), text.find(END)) {
        (Some(begin), Some(end)) if begin < end => {
            let after_begin = begin + BEGIN.len();
            Ok(format!(
                "{}\n{section}{}",
                &text[..after_begin],
                &text[end..]
            ))
        }
        (Some(_), Some(_)) => Err(SpliceError::MarkersOutOfOrder),
        (None, None) => {
            let mut out = text.trim_end().to_owned();
            let _ = write!(out, "\n\n## Step-count sweep\n\n{BEGIN}\n{section}{END}\n");
            Ok(out)
        }
        _ => Err(SpliceError::OneMarker),
    }
}

/// A file that could not be updated, with its path.
#[derive(Debug)]
pub struct UpdateError {
    /// The file.
    pub path: std::path::PathBuf,
    /// Why: reading, splicing or writing it.
    pub source: Box<dyn Error>,
}

impl fmt::Display for UpdateError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}: cannot update the sweep's section",
            self.path.display()
        )
    }
}

impl Error for UpdateError {
    fn source(&self) -> Option<&(dyn Error + 'static)> {
        Some(self.source.as_ref())
    }
}

/// Replaces the section of the file at `path` with `section` ([`splice`]).
pub fn update_file(path: &Path, section: &str) -> Result<(), UpdateError> {
    let fail = |source: Box<dyn Error>| UpdateError {
        path: path.to_owned(),
        source,
    };
    let text = std::fs::read_to_string(path).map_err(|e| fail(e.into()))?;
    let updated = splice(&text, section).map_err(|e| fail(e.into()))?;
    std::fs::write(path, updated).map_err(|e| fail(e.into()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_what_is_between_the_markers_and_keeps_the_rest() {
        let text = format!("# Doc\n\nbefore\n{BEGIN}\nold\nlines\n{END}\nafter\n");
        let out = splice(&text, "new\n").expect("both markers in order");
        assert_eq!(
            out,
            format!("# Doc\n\nbefore\n{BEGIN}\nnew\n{END}\nafter\n")
        );
        // Splicing again with the same section changes nothing.
        assert_eq!(splice(&out, "new\n").expect("still spliceable"), out);
    }

    #[test]
    fn appends_markers_under_a_heading_when_there_are_none() {
        let out = splice("# Doc\n\ntext\n\n\n", "new\n").expect("no markers is fine");
        assert_eq!(
            out,
            format!("# Doc\n\ntext\n\n## Step-count sweep\n\n{BEGIN}\nnew\n{END}\n")
        );
        assert_eq!(splice(&out, "new\n").expect("markers now"), out);
    }

    #[test]
    fn one_marker_or_markers_out_of_order_are_errors() {
        assert_eq!(
            splice(&format!("a\n{BEGIN}\nb\n"), "x"),
            Err(SpliceError::OneMarker)
        );
        assert_eq!(
            splice(&format!("a\n{END}\nb\n"), "x"),
            Err(SpliceError::OneMarker)
        );
        assert_eq!(
            splice(&format!("{END}\n{BEGIN}\n"), "x"),
            Err(SpliceError::MarkersOutOfOrder)
        );
    }

    #[test]
    fn a_missing_file_is_an_error_naming_it() {
        let path = Path::new("no/such/dir/performance.md");
        let err = update_file(path, "x").expect_err("no file");
        assert!(
            err.to_string().contains("no/such/dir/performance.md"),
            "{err}"
        );
        assert!(err.source().is_some());
    }
}
