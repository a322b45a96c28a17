//! Writing output files whole or not at all, without clobbering what the path names.
//!
//! A regular file (or a new path) is written to a temporary name beside it and renamed over
//! it, so that a reader never sees half a file and a failed run leaves the old file as it
//! was. A symbolic link is followed: the file it names is replaced (or made), and the link
//! stays.
//!
//! A path that names something other than a regular file (`/dev/null`, `/dev/stdout`, a
//! FIFO, a terminal) is opened and written in place. Renaming over it would replace the
//! device or pipe with a regular file: as root, `--csv /dev/null` would turn the machine's
//! `/dev/null` into a file that every later reader of it sees. Such a stream cannot be
//! written whole or not at all; it gets the bytes in one `write_all`.

use std::io::Write;
use std::path::{Path, PathBuf};

use crate::error::{Error, Result};

/// Writes `bytes` to `path`: whole or not at all for regular files, in place for devices
/// and pipes (see the module documentation).
///
/// # Errors
/// [`Error::Write`], naming `path`, when the file cannot be written or renamed.
pub fn write(path: &Path, bytes: &[u8]) -> Result<()> {
    let fail = |source| Error::Write {
        path: path.to_path_buf(),
        source,
    };
    match std::fs::metadata(path) {
        // Follows links: what the path finally names.
        Ok(meta) if !meta.is_file() && !meta.is_dir() => write_in_place(path, bytes).map_err(fail),
        // A regular file, a new path, or a directory (whose rename fails with the system's
        // own message).
        _ => write_renamed(&link_target(path), bytes).map_err(fail),
    }
}

/// Writes text; see [`write()`].
///
/// # Errors
/// As [`write()`].
pub fn write_text(path: &Path, text: &str) -> Result<()> {
    write(path, text.as_bytes())
}

/// Longest chain of symbolic links followed (Linux's own limit).
const MAX_LINKS: usize = 40;

/// The path a chain of symbolic links ends at, whether or not that exists yet: `path` itself
/// when it is no link.
fn link_target(path: &Path) -> PathBuf {
    let mut p = path.to_path_buf();
    for _ in 0..MAX_LINKS {
        let Some(next) = is_link(&p).then(|| std::fs::read_link(&p).ok()).flatten() else {
            break;
        };
        p = match p.parent() {
            Some(dir) if next.is_relative() => dir.join(next),
            _ => next,
        };
    }
    p
}

/// Whether `path` itself is a symbolic link.
fn is_link(path: &Path) -> bool {
    std::fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink())
}

fn write_in_place(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut out = std::fs::OpenOptions::new().write(true).open(path)?;
    out.write_all(bytes)?;
    out.flush()
}

fn write_renamed(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let file_name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = path.with_file_name(format!(".{file_name}.tmp{}", std::process::id()));
    let written = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if written.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    written
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::os::unix::fs::FileTypeExt;

    fn scratch(name: &str) -> PathBuf {
        let dir = std::env::temp_dir().join(format!(
            "ringtire-output-file-{name}-{}",
            std::process::id()
        ));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    /// The names in a directory, sorted.
    fn names_in(dir: &Path) -> Vec<std::ffi::OsString> {
        let mut names: Vec<_> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        names.sort();
        names
    }

    #[test]
    fn a_regular_file_is_replaced_whole_and_no_temporary_is_left() {
        let dir = scratch("regular");
        let path = dir.join("out.csv");
        std::fs::write(&path, "old, longer than the new text\n").unwrap();
        write_text(&path, "new\n").unwrap();
        assert_eq!(std::fs::read_to_string(&path).unwrap(), "new\n");
        let names = names_in(&dir);
        assert_eq!(names, ["out.csv"]);
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_failed_write_names_the_path_and_leaves_nothing() {
        let dir = scratch("failed");
        let path = dir.join("no-such-dir").join("out.csv");
        let err = write_text(&path, "x").unwrap_err();
        assert!(err.to_string().contains("no-such-dir/out.csv"), "{err}");
        assert!(!dir.join("no-such-dir").exists());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_symbolic_link_stays_a_link_and_its_file_gets_the_text() {
        let dir = scratch("link");
        let file = dir.join("data.csv");
        let link = dir.join("latest.csv");
        std::fs::write(&file, "old\n").unwrap();
        std::os::unix::fs::symlink(&file, &link).unwrap();
        write_text(&link, "new\n").unwrap();
        assert!(is_link(&link));
        assert_eq!(std::fs::read_to_string(&file).unwrap(), "new\n");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_link_to_a_file_not_yet_there_stays_a_link_and_the_file_is_made() {
        let dir = scratch("dangling");
        let link = dir.join("latest.csv");
        std::os::unix::fs::symlink("runs/first.csv", &link).unwrap();
        std::fs::create_dir(dir.join("runs")).unwrap();
        write_text(&link, "new\n").unwrap();
        assert!(is_link(&link));
        assert_eq!(
            std::fs::read_to_string(dir.join("runs/first.csv")).unwrap(),
            "new\n"
        );
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn a_fifo_is_written_in_place_and_stays_a_fifo() {
        let dir = scratch("fifo");
        let fifo = dir.join("pipe");
        let made = std::process::Command::new("mkfifo").arg(&fifo).status();
        assert!(made.is_ok_and(|s| s.success()), "mkfifo failed");
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
        };
        write_text(&fifo, "through the pipe\n").unwrap();
        // Checked before joining: a reader left waiting on a replaced FIFO never returns.
        assert!(
            std::fs::metadata(&fifo).unwrap().file_type().is_fifo(),
            "the FIFO was replaced by a regular file"
        );
        assert_eq!(reader.join().unwrap(), "through the pipe\n");
        let names = names_in(&dir);
        assert_eq!(names, ["pipe"], "no temporary file beside the FIFO");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
