//! A report's files in memory: each a name (relative to the output
//! directory, `/`-separated) and its bytes. Rendering is a pure function of
//! results to [`Files`]; [`crate::trace::csv::write_files`] puts them on
//! disk, and a page that inlines a figure reads it from here, not back from
//! the disk.

use crate::error::OutputError;

/// Rendered files, in the order they were added.
#[derive(Debug, Default)]
pub struct Files(Vec<(String, Vec<u8>)>);

impl Files {
    /// No files yet.
    pub fn new() -> Files {
        Files::default()
    }

    /// Add `name` with `bytes` (a later file of the same name replaces it).
    pub fn add(&mut self, name: impl Into<String>, bytes: impl Into<Vec<u8>>) {
        let (name, bytes) = (name.into(), bytes.into());
        match self.0.iter_mut().find(|(n, _)| *n == name) {
            Some(slot) => slot.1 = bytes,
            None => self.0.push((name, bytes)),
        }
    }

    /// The text of `name` (an SVG to inline in a page): an error naming the
    /// file if it was not rendered or is not UTF-8.
    pub fn text(&self, name: &str) -> Result<&str, OutputError> {
        let missing = |message: &str| OutputError::Encode {
            what: name.to_string(),
            message: message.to_string(),
        };
        let (_, bytes) =
            self.0.iter().find(|(n, _)| n == name).ok_or_else(|| missing("not rendered"))?;
        std::str::from_utf8(bytes).map_err(|_| missing("not UTF-8 text"))
    }

    /// The files' names, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.0.iter().map(|(n, _)| n.as_str())
    }

    /// (name, bytes) of each file, in order.
    pub fn iter(&self) -> impl Iterator<Item = (&str, &[u8])> {
        self.0.iter().map(|(n, b)| (n.as_str(), b.as_slice()))
    }
}

#[cfg(test)]
mod tests {
    use super::Files;

    #[test]
    fn a_file_is_added_once_and_read_back_by_name() {
        let mut f = Files::new();
        f.add("a.svg", "<svg/>");
        f.add("b.csv", vec![b'1']);
        f.add("a.svg", "<svg>2</svg>");
        f.add("sub/c.svg", "<svg/>");
        assert_eq!(f.names().collect::<Vec<_>>(), ["a.svg", "b.csv", "sub/c.svg"]);
        assert_eq!(f.text("a.svg").unwrap(), "<svg>2</svg>");
        let err = f.text("missing.svg").unwrap_err().to_string();
        assert!(err.contains("missing.svg") && err.contains("not rendered"), "{err}");
    }
}
