//! Golden-output tests: each case under `tests/golden/` is a program and/or
//! queries with the exact expected transcript and exit code.
//!
//! A case `NAME` is made of:
//! - `NAME.pl` (optional): consulted (passed on the command line);
//! - `NAME.in` (optional): fed to standard input (the batch toplevel reads
//!   queries from it and prints every answer);
//! - `NAME.args` (optional): extra command-line arguments, one per line,
//!   placed before the file (`-g`, `main`, `-t`, `halt` ...);
//!
//! In `.in` and `.args`, `@TMP@` is a temporary folder of the test run's
//! own (also `HOME`, `TMPDIR`, `TMP` and `TEMP`), so that cases that write
//! files never share them with another checkout or run; in the output that
//! folder is written `@TMP@` again, and the absolute path of `tests/golden`
//! (file names in loading messages) `@GOLDEN@`.
//! - `NAME.out`: the expected standard output and standard error, merged
//!   in the order they were written;
//! - `NAME.code` (optional, default 0): the expected exit status.
//!
//! `UPDATE_GOLDEN=1 cargo test --test golden` rewrites `.out` and `.code`
//! from the current behaviour, for review with `git diff`. Checking the
//! exit status as well as the text means a crash on the way out cannot
//! score as a pass.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

fn cases(dir: &Path) -> Vec<String> {
    let mut names: Vec<String> = std::fs::read_dir(dir)
        .expect("tests/golden exists")
        .filter_map(|e| e.ok())
        .filter_map(|e| {
            let p = e.path();
            let ext = p.extension()?.to_str()?.to_string();
            if ext == "out" {
                Some(p.file_stem()?.to_str()?.to_string())
            } else {
                None
            }
        })
        .collect();
    names.sort();
    names
}

/// A temporary folder of this test run's own, removed when the run ends, so
/// that two checkouts testing on one machine (or two runs of one) never
/// share a file.
struct RunDir(PathBuf);

impl RunDir {
    fn new() -> RunDir {
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let p =
            std::env::temp_dir().join(format!("envision-golden-{}-{nanos}", std::process::id()));
        std::fs::create_dir_all(&p).expect("create the run's temporary folder");
        RunDir(std::fs::canonicalize(&p).unwrap_or(p))
    }
}

impl Drop for RunDir {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.0);
    }
}

/// `@TMP@` in a case's input and arguments is the run's temporary folder.
fn expand(text: &str, tmp: &Path) -> String {
    text.replace(TMP, &tmp.display().to_string())
}

/// The placeholder for the run's temporary folder.
const TMP: &str = "@TMP@";
/// The placeholder for the absolute path of `tests/golden` (file names in
/// loading messages).
const GOLDEN: &str = "@GOLDEN@";

fn run_case(dir: &Path, name: &str, tmp: &Path) -> (String, i32) {
    let exe = env!("CARGO_BIN_EXE_envision");
    let mut cmd = String::new();
    cmd.push_str(&shell_quote(exe));
    let args = dir.join(format!("{name}.args"));
    if let Ok(a) = std::fs::read_to_string(&args) {
        for l in a.lines().filter(|l| !l.trim().is_empty()) {
            cmd.push(' ');
            cmd.push_str(&shell_quote(&expand(l, tmp)));
        }
    }
    let pl = dir.join(format!("{name}.pl"));
    if pl.exists() {
        cmd.push(' ');
        cmd.push_str(&shell_quote(&format!("{name}.pl")));
    }
    let input = std::fs::read_to_string(dir.join(format!("{name}.in")))
        .map(|t| expand(&t, tmp))
        .unwrap_or_default();
    cmd.push_str(" 2>&1");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(&cmd)
        .current_dir(dir)
        .env("HOME", tmp)
        .env("TMPDIR", tmp)
        .env("TMP", tmp)
        .env("TEMP", tmp)
        // A panic's trace would name source lines.
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("sh runs");
    // Feed standard input from a thread so that a case that prints much
    // before reading cannot deadlock against a full pipe.
    let mut stdin = child.stdin.take().expect("piped stdin");
    let feeder = std::thread::spawn(move || {
        let _ = stdin.write_all(input.as_bytes());
    });
    let out = child.wait_with_output().expect("sh finishes");
    let _ = feeder.join();
    let text = String::from_utf8_lossy(&out.stdout)
        .replace(&tmp.display().to_string(), TMP)
        .replace(&dir.display().to_string(), GOLDEN);
    (text, out.status.code().unwrap_or(-1))
}

fn shell_quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', "'\\''"))
}

#[test]
fn golden() {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/golden");
    let dir = std::fs::canonicalize(&dir).unwrap_or(dir);
    let tmp = RunDir::new();
    let update = std::env::var_os("UPDATE_GOLDEN").is_some();
    let only = std::env::var("GOLDEN_ONLY").ok();
    let mut failures = Vec::new();
    let names = cases(&dir);
    assert!(!names.is_empty(), "no golden cases found");
    for name in &names {
        if only.as_deref().is_some_and(|o| !name.contains(o)) {
            continue;
        }
        let (got, code) = run_case(&dir, name, &tmp.0);
        let out_p = dir.join(format!("{name}.out"));
        let code_p = dir.join(format!("{name}.code"));
        let want = std::fs::read_to_string(&out_p).unwrap_or_default();
        let want_code: i32 = std::fs::read_to_string(&code_p)
            .ok()
            .and_then(|s| s.trim().parse().ok())
            .unwrap_or(0);
        if update {
            std::fs::write(&out_p, &got).expect("write .out");
            if code != 0 {
                std::fs::write(&code_p, format!("{code}\n")).expect("write .code");
            } else if code_p.exists() {
                let _ = std::fs::remove_file(&code_p);
            }
            continue;
        }
        if got != want || code != want_code {
            failures.push(format!(
                "=== {name}: exit {code} (want {want_code})\n--- want\n{want}\n--- got\n{got}"
            ));
        }
    }
    if !failures.is_empty() {
        panic!(
            "{} of {} golden cases differ:\n{}",
            failures.len(),
            names.len(),
            failures.join("\n")
        );
    }
}
