//! The file system as SWI-Prolog's builtins see it: deleting, renaming and
//! listing files and folders, their sizes and times, the parts of a file
//! name, the working directory, temporary files and the clock.
//!
//! A knowledge base writes scenes, renders and logs next to itself; these
//! are the predicates SWI-Prolog users reach for to do it. An operating
//! system error is an ISO error over the argument: a missing file is
//! `existence_error(file, F)` (`directory` for folders), a refused one
//! `permission_error(Action, file, F)`.

use crate::library::args::{atom, opt_text, text};
use crate::machine::database::{Builtin, NativeFn::Det};
use crate::machine::error::{PResult, PrologError};
use crate::machine::Machine;
use crate::term::Cell;
use std::path::Path;
use std::sync::atomic::{AtomicU64, Ordering};
use std::time::{SystemTime, UNIX_EPOCH};

/// The error for an operating system failure over `what` (`file` or
/// `directory`) named by the cell `c`.
fn os_error(e: &std::io::Error, action: &str, what: &str, c: Cell) -> PrologError {
    match e.kind() {
        std::io::ErrorKind::NotFound => PrologError::existence_err(what, c),
        _ => PrologError::permission_err(action, what, c),
    }
}

fn seconds(t: SystemTime) -> f64 {
    match t.duration_since(UNIX_EPOCH) {
        Ok(d) => d.as_secs_f64(),
        Err(e) => -e.duration().as_secs_f64(),
    }
}

/// `get_time(-Stamp)`: the wall clock, in seconds since 1970 (a float).
fn get_time(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    Ok(m.unify(a[0], Cell::Flt(seconds(SystemTime::now()))))
}

fn delete_file(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let f = text(m, a[0])?;
    if Path::new(&f).is_dir() {
        return Err(PrologError::permission_err("delete", "file", m.deref(a[0])));
    }
    std::fs::remove_file(&f).map_err(|e| os_error(&e, "delete", "file", m.deref(a[0])))?;
    Ok(true)
}

fn rename_file(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let (f, t) = (text(m, a[0])?, text(m, a[1])?);
    std::fs::rename(&f, &t).map_err(|e| os_error(&e, "rename", "file", m.deref(a[0])))?;
    Ok(true)
}

fn make_directory(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let d = text(m, a[0])?;
    std::fs::create_dir(&d).map_err(|e| match e.kind() {
        std::io::ErrorKind::AlreadyExists => {
            PrologError::permission_err("create", "directory", m.deref(a[0]))
        }
        _ => os_error(&e, "create", "directory", m.deref(a[0])),
    })?;
    Ok(true)
}

/// `make_directory_path(+Dir)` (library(filesex)): the folder and every
/// missing parent; an existing folder is fine.
fn make_directory_path(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let d = text(m, a[0])?;
    std::fs::create_dir_all(&d).map_err(|e| os_error(&e, "create", "directory", m.deref(a[0])))?;
    Ok(true)
}

fn delete_directory(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let d = text(m, a[0])?;
    std::fs::remove_dir(&d).map_err(|e| os_error(&e, "delete", "directory", m.deref(a[0])))?;
    Ok(true)
}

/// `directory_files(+Dir, -Entries)`: every entry, `.` and `..` included
/// as in SWI-Prolog, sorted (SWI gives the operating system's order, which
/// differs between machines).
fn directory_files(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let d = text(m, a[0])?;
    let rd = std::fs::read_dir(&d).map_err(|e| os_error(&e, "open", "directory", m.deref(a[0])))?;
    let mut names = vec![".".to_string(), "..".to_string()];
    for e in rd.flatten() {
        names.push(e.file_name().to_string_lossy().into_owned());
    }
    names.sort();
    let cells: Vec<Cell> = names.iter().map(|n| atom(n)).collect();
    let l = m.heap.list(&cells);
    Ok(m.unify(a[1], l))
}

fn metadata(m: &Machine, c: Cell) -> PResult<std::fs::Metadata> {
    let f = text(m, c)?;
    std::fs::metadata(&f).map_err(|e| os_error(&e, "access", "file", m.deref(c)))
}

fn size_file(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let md = metadata(m, a[0])?;
    Ok(m.unify(a[1], Cell::Int(md.len() as i64)))
}

fn time_file(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let md = metadata(m, a[0])?;
    let t = md
        .modified()
        .map_err(|e| os_error(&e, "access", "file", m.deref(a[0])))?;
    Ok(m.unify(a[1], Cell::Flt(seconds(t))))
}

/// `same_file(+F1, +F2)`: the same file, however named; names of files
/// that do not exist are compared as text.
fn same_file(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let (x, y) = (text(m, a[0])?, text(m, a[1])?);
    match (std::fs::canonicalize(&x), std::fs::canonicalize(&y)) {
        (Ok(p), Ok(q)) => Ok(p == q),
        _ => Ok(x == y),
    }
}

fn is_absolute_file_name(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let f = text(m, a[0])?;
    Ok(Path::new(&f).is_absolute() || f.starts_with('~'))
}

/// `file_base_name(+Path, -File)`: what follows the last `/`.
fn file_base_name(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let p = text(m, a[0])?;
    let base = match p.rfind('/') {
        Some(i) => &p[i + 1..],
        None => &p,
    };
    Ok(m.unify(a[1], atom(base)))
}

/// `file_directory_name(+Path, -Dir)`: what precedes the last `/` (`.` for
/// a bare name, `/` at the root), trailing slashes ignored as SWI does.
fn file_directory_name(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let p = text(m, a[0])?;
    let trimmed = p.trim_end_matches('/');
    let dir = if trimmed.is_empty() && p.starts_with('/') {
        "/".to_string()
    } else {
        match trimmed.rfind('/') {
            Some(0) => "/".to_string(),
            Some(i) => trimmed[..i].trim_end_matches('/').to_string(),
            None => ".".to_string(),
        }
    };
    Ok(m.unify(a[1], atom(&dir)))
}

/// `file_name_extension(?Base, ?Ext, ?Name)`: Name is Base with extension
/// Ext (given with or without its dot). With Name given it is split at the
/// last dot of its last part (an extension given must match); otherwise
/// Base gets `.Ext` unless it already ends with it.
fn file_name_extension(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let ext = opt_text(m, a[1])?.map(|e| e.trim_start_matches('.').to_string());
    if let Some(name) = opt_text(m, a[2])? {
        let start = name.rfind('/').map_or(0, |i| i + 1);
        return match ext {
            Some(e) if e.is_empty() => Ok(m.unify(a[0], atom(&name))),
            Some(e) => match name.strip_suffix(&format!(".{e}")) {
                Some(b) if b.len() >= start => Ok(m.unify(a[0], atom(b))),
                _ => Ok(false),
            },
            None => {
                let (b, e) = match name[start..].rfind('.') {
                    Some(i) if i > 0 => (&name[..start + i], &name[start + i + 1..]),
                    _ => (name.as_str(), ""),
                };
                Ok(m.unify(a[0], atom(b)) && m.unify(a[1], atom(e)))
            }
        };
    }
    let base = text(m, a[0])?;
    let Some(e) = ext else {
        return Err(PrologError::Instantiation);
    };
    let name = if e.is_empty() || base.ends_with(&format!(".{e}")) {
        base
    } else {
        format!("{base}.{e}")
    };
    Ok(m.unify(a[2], atom(&name)))
}

/// `directory_file_path(?Dir, ?File, ?Path)` (library(filesex)): Path is
/// File in Dir, with one `/` between them; an absolute File is the Path.
/// With only Path given it is split at its last `/`.
fn directory_file_path(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    match (opt_text(m, a[0])?, opt_text(m, a[1])?) {
        (Some(d), Some(f)) => {
            let p = if f.starts_with('/') || d.is_empty() || d == "." {
                f
            } else if d.ends_with('/') {
                format!("{d}{f}")
            } else {
                format!("{d}/{f}")
            };
            Ok(m.unify(a[2], atom(&p)))
        }
        _ => {
            let p = text(m, a[2])?;
            let (d, f) = match p.rfind('/') {
                Some(0) => ("/", &p[1..]),
                Some(i) => (&p[..i], &p[i + 1..]),
                None => (".", p.as_str()),
            };
            Ok(m.unify(a[0], atom(d)) && m.unify(a[1], atom(f)))
        }
    }
}

/// `working_directory(-Old, +New)`: Old is the working directory (ending
/// in `/`, as SWI writes it); a New that names another one moves there. The
/// working directory belongs to the process: every engine sees the move.
fn working_directory(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let cwd = std::env::current_dir()
        .map(|p| p.display().to_string())
        .unwrap_or_else(|_| "/".into());
    let old = if cwd.ends_with('/') {
        cwd
    } else {
        format!("{cwd}/")
    };
    if !m.unify(a[0], atom(&old)) {
        return Ok(false);
    }
    if let Some(new) = opt_text(m, a[1])? {
        if new.trim_end_matches('/') != old.trim_end_matches('/') {
            std::env::set_current_dir(&new)
                .map_err(|e| os_error(&e, "change", "directory", m.deref(a[1])))?;
        }
    }
    Ok(true)
}

/// The folder for temporary files: `TMP`, `TEMP`, then the system's (the
/// `TMPDIR` variable, else `/tmp`), as SWI-Prolog's `tmp_dir` flag.
pub fn tmp_dir() -> String {
    std::env::var("TMP")
        .or_else(|_| std::env::var("TEMP"))
        .unwrap_or_else(|_| std::env::temp_dir().display().to_string())
}

/// Numbers the temporary files of this process (with the process id, a
/// name no other process and no other engine has).
static TMP_COUNTER: AtomicU64 = AtomicU64::new(0);

/// `tmp_file(+Base, -Name)`: a fresh name for a temporary file,
/// `TmpDir/envision_Base_Pid_N`. The file is not created.
fn tmp_file(m: &mut Machine, a: &[Cell]) -> PResult<bool> {
    let base = text(m, a[0])?;
    let n = TMP_COUNTER.fetch_add(1, Ordering::Relaxed);
    let dir = tmp_dir();
    let dir = dir.trim_end_matches('/');
    let name = format!("{dir}/envision_{base}_{}_{n}", std::process::id());
    Ok(m.unify(a[1], atom(&name)))
}

/// This file's table.
pub const FILES: &[Builtin] = &[
    Builtin {
        name: "get_time",
        arity: 1,
        func: Det(get_time),
        modes: "-float",
        doc: "The wall clock in seconds since 1970 (a float).",
        iso: false,
    },
    Builtin {
        name: "delete_file",
        arity: 1,
        func: Det(delete_file),
        modes: "+file",
        doc: "Delete a file.",
        iso: false,
    },
    Builtin {
        name: "rename_file",
        arity: 2,
        func: Det(rename_file),
        modes: "+file, +file",
        doc: "Rename (move) a file.",
        iso: false,
    },
    Builtin {
        name: "make_directory",
        arity: 1,
        func: Det(make_directory),
        modes: "+directory",
        doc: "Create a folder (its parent must exist).",
        iso: false,
    },
    Builtin {
        name: "make_directory_path",
        arity: 1,
        func: Det(make_directory_path),
        modes: "+directory",
        doc: "Create a folder and its missing parents (library(filesex)).",
        iso: false,
    },
    Builtin {
        name: "delete_directory",
        arity: 1,
        func: Det(delete_directory),
        modes: "+directory",
        doc: "Delete an empty folder.",
        iso: false,
    },
    Builtin {
        name: "directory_files",
        arity: 2,
        func: Det(directory_files),
        modes: "+directory, -list",
        doc: "The entries of a folder (with . and ..), sorted.",
        iso: false,
    },
    Builtin {
        name: "size_file",
        arity: 2,
        func: Det(size_file),
        modes: "+file, -integer",
        doc: "The size of a file in bytes.",
        iso: false,
    },
    Builtin {
        name: "time_file",
        arity: 2,
        func: Det(time_file),
        modes: "+file, -float",
        doc: "When a file was last modified, as get_time/1 counts.",
        iso: false,
    },
    Builtin {
        name: "same_file",
        arity: 2,
        func: Det(same_file),
        modes: "+file, +file",
        doc: "Both names name the same file.",
        iso: false,
    },
    Builtin {
        name: "is_absolute_file_name",
        arity: 1,
        func: Det(is_absolute_file_name),
        modes: "+file",
        doc: "The name starts at the root (or at ~).",
        iso: false,
    },
    Builtin {
        name: "file_base_name",
        arity: 2,
        func: Det(file_base_name),
        modes: "+file, -atom",
        doc: "The part of a path after its last /.",
        iso: false,
    },
    Builtin {
        name: "file_directory_name",
        arity: 2,
        func: Det(file_directory_name),
        modes: "+file, -atom",
        doc: "The folder part of a path (. for a bare name).",
        iso: false,
    },
    Builtin {
        name: "file_name_extension",
        arity: 3,
        func: Det(file_name_extension),
        modes: "?atom, ?atom, ?atom",
        doc: "Name is Base with extension Ext (split or join).",
        iso: false,
    },
    Builtin {
        name: "directory_file_path",
        arity: 3,
        func: Det(directory_file_path),
        modes: "?atom, ?atom, ?atom",
        doc: "Path is File in Dir, one / between (library(filesex)).",
        iso: false,
    },
    Builtin {
        name: "working_directory",
        arity: 2,
        func: Det(working_directory),
        modes: "-atom, +atom",
        doc: "Old is the working directory; move to New unless it is the same.",
        iso: false,
    },
    Builtin {
        name: "tmp_file",
        arity: 2,
        func: Det(tmp_file),
        modes: "+atom, -atom",
        doc: "A fresh name for a temporary file in the tmp_dir folder.",
        iso: false,
    },
];
