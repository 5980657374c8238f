//! Which renderer draws: the `renderer` flag (`auto`, `gpu`, `cpu`).
//!
//! The GPU renderer is opened at most once per process (adapter, device
//! and pipeline are expensive) and shared by every engine behind a `Mutex`;
//! the CPU one is stateless. `auto` takes the GPU when one opened, else
//! says once on standard error that it uses the CPU; `gpu` without an
//! adapter is an error for the caller to raise.

use super::gpu::GpuRenderer;
use super::raycast::CpuRenderer;
use super::IdRenderer;
use std::sync::{Mutex, Once, OnceLock};

static GPU: OnceLock<Result<Mutex<GpuRenderer>, String>> = OnceLock::new();
static SAID: Once = Once::new();

/// The shared GPU renderer, opened on first use; `Err` says why there is none.
fn gpu() -> &'static Result<Mutex<GpuRenderer>, String> {
    GPU.get_or_init(|| GpuRenderer::new().map(Mutex::new))
}

/// Run `f` with the renderer the flag value `choice` names (`cpu`, `gpu`
/// or `auto`; anything else is taken as `auto`). `Err(reason)` only for
/// `gpu` when no GPU renderer can be opened.
pub fn with_renderer<R>(
    choice: &str,
    f: impl FnOnce(&mut dyn IdRenderer) -> R,
) -> Result<R, String> {
    if choice == "cpu" {
        return Ok(f(&mut CpuRenderer));
    }
    match gpu() {
        Ok(g) => {
            // A panic in another thread's render leaves the renderer as
            // it was between calls: keep using it.
            let mut r = g.lock().unwrap_or_else(|p| p.into_inner());
            Ok(f(&mut *r))
        }
        Err(e) if choice == "gpu" => Err(e.clone()),
        Err(e) => {
            SAID.call_once(|| {
                eprintln!("% envision: no GPU adapter ({e}); using the CPU renderer");
            });
            Ok(f(&mut CpuRenderer))
        }
    }
}

/// The name of the renderer `choice` resolves to (`cpu` or `gpu`), without
/// rendering; `Err` as for [`with_renderer`].
pub fn resolved(choice: &str) -> Result<&'static str, String> {
    if choice == "cpu" {
        return Ok("cpu");
    }
    match gpu() {
        Ok(_) => Ok("gpu"),
        Err(e) if choice == "gpu" => Err(e.clone()),
        Err(_) => Ok("cpu"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_flag_picks_the_renderer() {
        assert_eq!(with_renderer("cpu", |r| r.name()), Ok("cpu"));
        assert_eq!(resolved("cpu"), Ok("cpu"));
        // `gpu` renders on the GPU or says why not; `auto` always renders,
        // on the GPU exactly when `gpu` can.
        let gpu = with_renderer("gpu", |r| r.name());
        assert_eq!(gpu.clone(), resolved("gpu"));
        match &gpu {
            Ok(n) => assert_eq!(*n, "gpu"),
            Err(e) => assert!(!e.is_empty()),
        }
        let auto = with_renderer("auto", |r| r.name()).expect("auto always renders");
        assert_eq!(auto, if gpu.is_ok() { "gpu" } else { "cpu" });
        assert_eq!(resolved("auto"), Ok(auto));
    }
}
