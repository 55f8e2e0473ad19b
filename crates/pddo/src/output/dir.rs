//! The output directory of a run, owned for the length of the run.
//!
//! [`OutputDir::claim`] creates `DIR` and takes an exclusive advisory lock (`flock`) on
//! `DIR/.pddo.lock` before any other file of `DIR` is touched, and writes the process id into
//! it once the directory is accepted (a refused run changes nothing). A second run on the same directory finds the lock held and is refused with the
//! holder's pid; the lock goes with the process, however it ends. The lock file itself stays
//! (removing it would let two runs lock two different files of the same name).
//!
//! Inside the locked directory the results of an earlier run of the same name (`NAME.pvd`,
//! `vtk/*.vtu`, `NAME.h5`, `.NAME.h5.partial`, `NAME.xdmf`, `summary.json`) are refused, or with
//! [`Existing::Replace`] removed (those files only; a symbolic link among them is removed,
//! never followed: so is one planted as `vtk/`, whose target the run would write into).

use std::fs::{self, File, OpenOptions};
use std::io::{self, Read, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

/// The lock file of an output directory.
pub const LOCK_FILE: &str = ".pddo.lock";

/// What to do with the results of an earlier run found in the directory.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Existing {
    /// Refuse the directory (`pddo run` without `--overwrite`).
    Refuse,
    /// Remove them before the run writes anything.
    Replace,
}

/// Why a directory cannot be claimed; every message names it.
#[derive(Debug, thiserror::Error)]
pub enum DirError {
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: io::Error },
    #[error(
        "{}: the output directory {} is locked by another pddo run (pid {pid}); wait for it to \
         end or choose another --out",
        lock.display(),
        dir.display()
    )]
    Locked {
        dir: PathBuf,
        lock: PathBuf,
        pid: String,
    },
    #[error(
        "{}: holds the results of another run ({}); pass --overwrite to replace them, or choose \
         another --out",
        dir.display(),
        listing(files)
    )]
    Occupied { dir: PathBuf, files: Vec<String> },
}

/// A claimed output directory; the lock is held until this is dropped.
#[derive(Debug)]
pub struct OutputDir {
    path: PathBuf,
    _lock: File,
}

impl OutputDir {
    /// Create `dir`, lock it, and refuse or remove the results of an earlier run named `name`.
    pub fn claim(dir: &Path, name: &str, existing: Existing) -> Result<OutputDir, DirError> {
        let io_err = |path: &Path| {
            let path = path.to_path_buf();
            move |source| DirError::Io { path, source }
        };
        fs::create_dir_all(dir).map_err(io_err(dir))?;
        let lock_path = dir.join(LOCK_FILE);
        let mut lock = OpenOptions::new()
            .read(true)
            .write(true)
            .create(true)
            .truncate(false)
            .custom_flags(libc::O_NOFOLLOW)
            .open(&lock_path)
            .map_err(io_err(&lock_path))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(fs::TryLockError::WouldBlock) => {
                let mut text = String::new();
                let pid = match lock.read_to_string(&mut text) {
                    Ok(_) if !text.trim().is_empty() => text.trim().to_string(),
                    _ => "unknown".to_string(),
                };
                return Err(DirError::Locked {
                    dir: dir.to_path_buf(),
                    lock: lock_path,
                    pid,
                });
            }
            Err(fs::TryLockError::Error(e)) => return Err(io_err(&lock_path)(e)),
        }
        let found = results(dir, name).map_err(io_err(dir))?;
        if !found.is_empty() {
            if existing == Existing::Refuse {
                return Err(DirError::Occupied {
                    dir: dir.to_path_buf(),
                    files: found,
                });
            }
            for file in &found {
                let path = dir.join(file);
                fs::remove_file(&path).map_err(io_err(&path))?;
            }
        }
        lock.set_len(0)
            .and_then(|()| writeln!(lock, "{}", std::process::id()))
            .and_then(|()| lock.flush())
            .map_err(io_err(&lock_path))?;
        Ok(OutputDir {
            path: dir.to_path_buf(),
            _lock: lock,
        })
    }

    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// The files found, the `.vtu` files as their count and first name when there are many.
fn listing(files: &[String]) -> String {
    let (vtus, others): (Vec<&String>, Vec<&String>) = files.iter().partition(|f| f.starts_with("vtk/"));
    let mut parts: Vec<String> = others.into_iter().cloned().collect();
    match vtus.as_slice() {
        [] => {}
        [one] => parts.push(one.to_string()),
        [first, ..] => parts.push(format!("{} files {first} ...", vtus.len())),
    }
    parts.join(", ")
}

/// The results of a run named `name` in `dir`, relative to it, sorted.
fn results(dir: &Path, name: &str) -> io::Result<Vec<String>> {
    let exists = |path: &Path| fs::symlink_metadata(path).is_ok();
    let mut found: Vec<String> = [
        format!("{name}.pvd"),
        format!("{name}.h5"),
        format!(".{name}.h5.partial"),
        format!("{name}.xdmf"),
        "summary.json".to_string(),
    ]
    .into_iter()
    .filter(|file| exists(&dir.join(file)))
    .collect();
    let vtk = dir.join("vtk");
    if fs::symlink_metadata(&vtk).is_ok_and(|m| m.is_symlink()) {
        found.push("vtk".to_string());
    } else if fs::symlink_metadata(&vtk).is_ok_and(|m| m.is_dir()) {
        let mut vtus: Vec<String> = fs::read_dir(&vtk)?
            .filter_map(|entry| entry.ok()?.file_name().into_string().ok())
            .filter(|file| file.ends_with(".vtu"))
            .map(|file| format!("vtk/{file}"))
            .collect();
        vtus.sort();
        found.extend(vtus);
    }
    Ok(found)
}
