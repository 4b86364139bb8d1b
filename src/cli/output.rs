//! Writing what a subcommand rendered: a report to a file or standard
//! output, a set of CSV files into a directory.

use std::path::Path;

use super::CliError;
use capsim::error::OutputError;
use capsim::trace::csv::write_atomic;

/// Write `text` to `path` (atomically) and say so, or print it.
pub fn print_or_write(path: Option<&Path>, text: &str) -> Result<(), CliError> {
    match path {
        Some(p) => {
            write_atomic(p, text.as_bytes())?;
            println!("wrote {}", p.display());
        }
        None => print!("{text}"),
    }
    Ok(())
}

/// Create `dir` and write each (file name, encoded bytes) into it.
pub fn write_csvs(
    dir: &Path,
    files: Vec<(&str, Result<Vec<u8>, csv::Error>)>,
) -> Result<(), CliError> {
    std::fs::create_dir_all(dir)
        .map_err(|source| OutputError::Io { path: dir.to_path_buf(), source })?;
    for (name, bytes) in files {
        write_atomic(&dir.join(name), &bytes.map_err(OutputError::encode(name))?)?;
    }
    Ok(())
}
