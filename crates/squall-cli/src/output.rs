//! Outputs written atomically. Every command reserves its outputs before the work starts —
//! which checks that each target's directory exists and is writable, by creating a
//! temporary file (or directory) next to the target — writes into the temporaries, and
//! renames them onto the targets only once everything has succeeded. A failed command
//! leaves existing files as they were and removes its temporaries.

use crate::error::{CliError, CliResult};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

static COUNTER: AtomicUsize = AtomicUsize::new(0);

/// A fresh temporary name next to `target`: hidden, unique to this process, with the
/// target's extension kept (the plot backends choose the format from it).
fn temp_name(target: &Path) -> PathBuf {
    let name = target.file_name().map_or("out".into(), |n| n.to_string_lossy().into_owned());
    let n = COUNTER.fetch_add(1, Ordering::Relaxed);
    let ext = target.extension().map_or(String::new(), |e| format!(".{}", e.to_string_lossy()));
    target.with_file_name(format!(".{name}.squall-tmp-{}-{n}{ext}", std::process::id()))
}

/// The directory `target` goes into ("." for a bare file name).
fn parent_of(target: &Path) -> &Path {
    match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// One output file, reserved: written at [`Output::path`], renamed onto its target by
/// [`Output::commit`], removed if dropped uncommitted.
#[derive(Debug)]
pub struct Output {
    target: PathBuf,
    temp: PathBuf,
    done: bool,
}

impl Output {
    /// Reserve `target`: its directory must exist and be writable, and the target must
    /// not be a directory.
    pub fn reserve(target: &Path) -> CliResult<Self> {
        let shown = target.display();
        let dir = parent_of(target);
        if !dir.is_dir() {
            return Err(CliError(format!("cannot write {shown}: the directory {} does not exist", dir.display())));
        }
        if target.is_dir() {
            return Err(CliError(format!("cannot write {shown}: it is a directory")));
        }
        let temp = temp_name(target);
        std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .open(&temp)
            .map_err(|e| CliError(format!("cannot write {shown}: {e}")))?;
        Ok(Self { target: target.to_path_buf(), temp, done: false })
    }

    /// Where to write (the temporary file).
    pub fn path(&self) -> &Path {
        &self.temp
    }

    /// The final name.
    pub fn target(&self) -> &Path {
        &self.target
    }

    /// `e` with the temporary's name replaced by the target's (for errors of code that
    /// only saw the temporary, such as the plot backends).
    pub fn named(&self, e: CliError) -> CliError {
        CliError(e.0.replace(&self.temp.display().to_string(), &self.target.display().to_string()))
    }

    /// A buffered writer on the temporary file (truncated).
    pub fn writer(&self) -> CliResult<std::io::BufWriter<std::fs::File>> {
        let f = std::fs::File::create(&self.temp)
            .map_err(|e| CliError(format!("cannot write {}: {e}", self.target.display())))?;
        Ok(std::io::BufWriter::new(f))
    }

    /// Rename the temporary onto the target.
    pub fn commit(mut self) -> CliResult {
        std::fs::rename(&self.temp, &self.target)
            .map_err(|e| CliError(format!("cannot write {}: {e}", self.target.display())))?;
        self.done = true;
        Ok(())
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_file(&self.temp);
        }
    }
}

/// A directory of outputs, staged: the directory is created, files are written under
/// [`StagedDir::path`] in a hidden temporary directory inside it, and [`StagedDir::commit`]
/// moves each into place; dropped uncommitted, the temporary directory is removed.
#[derive(Debug)]
pub struct StagedDir {
    dir: PathBuf,
    temp: PathBuf,
    done: bool,
}

impl StagedDir {
    /// Create `dir` (and its parents) and the staging directory in it.
    pub fn create(dir: &Path) -> CliResult<Self> {
        if dir.exists() && !dir.is_dir() {
            return Err(CliError(format!("cannot create directory {}: a file of that name exists", dir.display())));
        }
        std::fs::create_dir_all(dir)
            .map_err(|e| CliError(format!("cannot create directory {}: {e}", dir.display())))?;
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let temp = dir.join(format!(".squall-tmp-{}-{n}", std::process::id()));
        std::fs::create_dir(&temp).map_err(|e| CliError(format!("cannot write in {}: {e}", dir.display())))?;
        Ok(Self { dir: dir.to_path_buf(), temp, done: false })
    }

    /// Where to write the output `name` (relative to the directory; subdirectories are
    /// created).
    pub fn path(&self, name: &str) -> CliResult<PathBuf> {
        let p = self.temp.join(name);
        if let Some(parent) = p.parent() {
            std::fs::create_dir_all(parent)
                .map_err(|e| CliError(format!("cannot create directory {}: {e}", parent.display())))?;
        }
        Ok(p)
    }

    /// `e` with the staging directory's name replaced by the directory's.
    pub fn named(&self, e: CliError) -> CliError {
        CliError(e.0.replace(&self.temp.display().to_string(), &self.dir.display().to_string()))
    }

    /// The staging directory itself (for code that writes several files into one
    /// directory).
    pub fn staging(&self) -> &Path {
        &self.temp
    }

    /// Move every staged file into the directory, replacing files of the same name.
    pub fn commit(mut self) -> CliResult {
        move_tree(&self.temp, &self.dir)?;
        let _ = std::fs::remove_dir_all(&self.temp);
        self.done = true;
        Ok(())
    }
}

fn move_tree(from: &Path, to: &Path) -> CliResult {
    let entries = std::fs::read_dir(from).map_err(|e| CliError(format!("cannot read {}: {e}", from.display())))?;
    for entry in entries {
        let entry = entry.map_err(|e| CliError(format!("cannot read {}: {e}", from.display())))?;
        let (src, dst) = (entry.path(), to.join(entry.file_name()));
        if src.is_dir() {
            std::fs::create_dir_all(&dst)
                .map_err(|e| CliError(format!("cannot create directory {}: {e}", dst.display())))?;
            move_tree(&src, &dst)?;
        } else {
            std::fs::rename(&src, &dst).map_err(|e| CliError(format!("cannot write {}: {e}", dst.display())))?;
        }
    }
    Ok(())
}

impl Drop for StagedDir {
    fn drop(&mut self) {
        if !self.done {
            let _ = std::fs::remove_dir_all(&self.temp);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dir(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("squall-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    #[test]
    fn a_dropped_output_leaves_the_old_file() {
        let d = dir("drop");
        let t = d.join("x.csv");
        std::fs::write(&t, "old").unwrap();
        let o = Output::reserve(&t).unwrap();
        std::fs::write(o.path(), "new").unwrap();
        assert!(o.path().to_string_lossy().ends_with(".csv"));
        drop(o);
        assert_eq!(std::fs::read_to_string(&t).unwrap(), "old");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1, "the temporary is removed");
        let o = Output::reserve(&t).unwrap();
        std::fs::write(o.path(), "new").unwrap();
        o.commit().unwrap();
        assert_eq!(std::fs::read_to_string(&t).unwrap(), "new");
        assert_eq!(std::fs::read_dir(&d).unwrap().count(), 1);
    }

    #[test]
    fn reserve_checks_the_directory() {
        let d = dir("check");
        let e = Output::reserve(&d.join("nodir/x.png")).unwrap_err().0;
        assert!(e.contains("nodir/x.png") && e.contains("does not exist"), "{e}");
        let e = Output::reserve(&d).unwrap_err().0;
        assert!(e.contains("is a directory"), "{e}");
    }

    #[test]
    fn a_staged_directory_moves_its_files_on_commit_only() {
        let d = dir("staged");
        let out = d.join("out");
        let s = StagedDir::create(&out).unwrap();
        std::fs::write(s.path("a/b.txt").unwrap(), "1").unwrap();
        drop(s);
        assert_eq!(std::fs::read_dir(&out).unwrap().count(), 0);
        let s = StagedDir::create(&out).unwrap();
        std::fs::write(s.path("a/b.txt").unwrap(), "2").unwrap();
        std::fs::write(s.path("c.txt").unwrap(), "3").unwrap();
        s.commit().unwrap();
        assert_eq!(std::fs::read_to_string(out.join("a/b.txt")).unwrap(), "2");
        assert_eq!(std::fs::read_to_string(out.join("c.txt")).unwrap(), "3");
        assert_eq!(std::fs::read_dir(&out).unwrap().count(), 2);
    }
}
