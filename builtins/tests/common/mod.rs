//! Test support for the world library's integration tests and benches
//! (`mod common;` in a test, `#[path]` from a bench): helpers that panic or
//! skip, which do not belong in the shipped library.
//!
//! A test that needs the real models (`../shared/data`) or a GPU skips on
//! a person's machine that lacks them, saying "skipped" on standard error
//! (written past the test harness's capture, so that `cargo test` shows
//! it). CI is strict: with `ENVISION_REQUIRE_DATA=1` a missing data folder
//! fails the test, and with `ENVISION_STRICT_GPU=1` a GPU that exists but
//! does not open fails it; only a machine with no adapter at all (no GPU,
//! no Mesa software driver) still skips, and says so. `.ci/run` sets both.
#![allow(dead_code)]

use envision_builtins::embed::holds;
use envision_builtins::seeing::gpu::{self, GpuRenderer, OpenError};
use envision_interpreter::Machine;
use std::io::Write;
use std::path::PathBuf;

/// Run `goal` and panic with it if it does not succeed: tests and benches
/// set up scenes goal by goal.
pub fn assert_holds(m: &mut Machine, goal: &str) {
    assert!(holds(m, goal).unwrap_or(false), "{goal}");
}

/// Is the variable set to something other than empty or `0`?
fn env_on(name: &str) -> bool {
    std::env::var(name).is_ok_and(|v| !v.is_empty() && v != "0")
}

/// Say on standard error, past the harness's capture.
fn say(msg: &str) {
    let _ = writeln!(std::io::stderr(), "{msg}");
}

/// The folder of real models made by others (the PR2, the IAI kitchen,
/// household objects): `ENVISION_DATA` when it names a folder, else
/// `../shared/data` beside the checkout.
pub fn find_shared_data() -> Option<PathBuf> {
    if let Ok(d) = std::env::var("ENVISION_DATA") {
        let p = PathBuf::from(d);
        if p.is_dir() {
            return Some(p);
        }
    }
    let p = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../shared/data");
    p.is_dir().then_some(p)
}

/// The real models for `test`; `None` (the caller returns, having
/// checked nothing) on a machine without them, said as "skipped". Panics
/// under `ENVISION_REQUIRE_DATA=1`.
pub fn shared_data(test: &str) -> Option<PathBuf> {
    let d = find_shared_data();
    if d.is_none() {
        assert!(
            !env_on("ENVISION_REQUIRE_DATA"),
            "{test}: ENVISION_REQUIRE_DATA is set but ../shared/data (or ENVISION_DATA) is absent"
        );
        say(&format!("{test}: skipped: ../shared/data absent"));
    }
    d
}

/// A GPU renderer for `test`, or `None` where the machine has no adapter
/// (said as "skipped"). Another failure to open one skips on a person's
/// machine and panics under `ENVISION_STRICT_GPU=1`.
pub fn gpu(test: &str) -> Option<GpuRenderer> {
    gpu::quiet_mesa_loaders();
    match GpuRenderer::new() {
        Ok(g) => {
            say(&format!("{test}: GPU adapter: {}", g.adapter()));
            Some(g)
        }
        Err(OpenError::NoAdapter) => {
            say(&format!("{test}: skipped: no GPU adapter on this machine (neither Vulkan nor GL, not even Mesa's software one)"));
            None
        }
        Err(e) => {
            assert!(
                !env_on("ENVISION_STRICT_GPU"),
                "{test}: a GPU adapter exists but did not open: {e}"
            );
            say(&format!("{test}: skipped: {e}"));
            None
        }
    }
}
