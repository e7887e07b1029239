//! Atomic output: every file the tools write appears whole or not at all.
//!
//! Content goes to a temporary file in the destination's directory, is flushed and synced, and
//! is then renamed over the destination, so a reader never sees a half-written dataset, blob,
//! report or plot. Every file gets ordinary permissions (0644, or those of the file it replaces),
//! not the temporary file's private 0600.

use std::io::{BufWriter, Write};
use std::path::Path;

use tempfile::NamedTempFile;

use crate::error::ToolError;

/// Writes a file atomically: `write` fills a buffered temporary file that then replaces `path`.
pub fn write_atomically<F>(path: &Path, write: F) -> Result<(), ToolError>
where
    F: FnOnce(&mut dyn Write) -> std::io::Result<()>,
{
    let tmp = temp_beside(path).map_err(|e| ToolError::io(path, e))?;
    {
        let mut out = BufWriter::new(tmp.as_file());
        write(&mut out).map_err(|e| ToolError::io(path, e))?;
        out.flush().map_err(|e| ToolError::io(path, e))?;
    }
    persist(tmp, path).map_err(|e| ToolError::io(path, e))
}

/// An empty temporary file in `path`'s directory, with `path`'s extension (for writers that pick
/// a format by it); [`persist`] then moves it to `path`. A missing directory is named as such,
/// and the temporary name never appears in an error.
pub fn temp_beside(path: &Path) -> std::io::Result<NamedTempFile> {
    let dir = match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    };
    let suffix = path.extension().map(|e| format!(".{}", e.to_string_lossy())).unwrap_or_default();
    tempfile::Builder::new().prefix(".modrc-").suffix(&suffix).tempfile_in(dir).map_err(|e| {
        let kind = e.kind();
        if !dir.is_dir() {
            std::io::Error::new(kind, format!("directory {} does not exist", dir.display()))
        } else {
            std::io::Error::new(
                kind,
                format!("cannot create a file in {}: {}", dir.display(), std::io::Error::from(kind)),
            )
        }
    })
}

/// Gives `tmp` ordinary permissions (those of the file it replaces, else 0644: temporary files
/// are created 0600), syncs it and renames it over `path`.
pub fn persist(tmp: NamedTempFile, path: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        let mode = std::fs::metadata(path).map(|m| m.permissions().mode() & 0o777).unwrap_or(0o644);
        tmp.as_file().set_permissions(std::fs::Permissions::from_mode(mode))?;
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map(|_| ()).map_err(|e| e.error)
}

/// Refuses an existing file as the output directory `dir` (named as `--out`, the flag every
/// output directory comes from).
pub fn check_out_dir(dir: &Path) -> Result<(), ToolError> {
    if dir.exists() && !dir.is_dir() {
        return Err(ToolError::Options(format!("--out must be a directory: {} is a file", dir.display())));
    }
    Ok(())
}

/// Creates the output directory `dir` (and its parents) unless it exists ([`check_out_dir`]).
pub fn create_out_dir(dir: &Path) -> Result<(), ToolError> {
    check_out_dir(dir)?;
    std::fs::create_dir_all(dir).map_err(|e| ToolError::io(dir, e))
}

/// Writes `bytes` to `path` atomically.
pub fn write_bytes(path: &Path, bytes: &[u8]) -> Result<(), ToolError> {
    write_file(path, bytes).map_err(|e| ToolError::io(path, e))
}

/// [`write_bytes`] for callers with their own error type (the plots).
pub fn write_file(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let tmp = temp_beside(path)?;
    tmp.as_file().write_all(bytes)?;
    persist(tmp, path)
}

/// Reads a whole file, naming it in the error.
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, ToolError> {
    std::fs::read(path).map_err(|e| ToolError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replaces_whole_or_leaves_the_old_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("out.txt");
        write_bytes(&path, b"first").unwrap();
        write_bytes(&path, b"second").unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        let failed = write_atomically(&path, |w| {
            w.write_all(b"partial")?;
            Err(std::io::Error::other("disk full"))
        });
        assert!(failed.is_err());
        assert_eq!(std::fs::read(&path).unwrap(), b"second");
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 1, "no temporary file left behind");
        #[cfg(unix)]
        {
            use std::os::unix::fs::PermissionsExt;
            assert_eq!(std::fs::metadata(&path).unwrap().permissions().mode() & 0o777, 0o644);
        }
    }

    #[test]
    fn a_missing_directory_is_named_and_the_temporary_name_is_not() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("nonexist").join("oa.csv");
        let e = write_bytes(&path, b"x").unwrap_err().to_string();
        let missing = dir.path().join("nonexist");
        assert!(e.contains(&format!("directory {} does not exist", missing.display())), "{e}");
        assert!(!e.contains(".modrc-") && !e.contains("at path"), "{e}");
    }
}
