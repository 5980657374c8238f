//! Which renderer draws: the `renderer` flag (`auto`, `gpu`, `cpu`).
//!
//! The GPU renderer is opened at most once per process (adapter, device
//! and pipeline are expensive) and shared by every engine behind a `Mutex`;
//! the CPU one is stateless. `auto` takes the GPU when a hardware adapter
//! opened; with none it says once on standard error that it uses the CPU,
//! and with only a software rasteriser (Mesa's lavapipe or llvmpipe) it
//! uses the CPU silently, since on a few cores the ray caster answers
//! `visible/3` several times faster (BENCHMARKS.md). `gpu` takes any
//! adapter, software included; without one it is an error for the caller
//! to raise. A GPU render that fails (device lost, out of memory) is done
//! again on the CPU, said once.

use super::gpu::GpuRenderer;
use super::raycast::CpuRenderer;
use super::IdRenderer;
use std::sync::{Mutex, Once, OnceLock};

static GPU: OnceLock<Result<Mutex<GpuRenderer>, String>> = OnceLock::new();
static SAID: Once = Once::new();
static FELL_BACK: Once = Once::new();

/// The shared GPU renderer, opened on first use; `Err` says why there is none.
fn gpu() -> &'static Result<Mutex<GpuRenderer>, String> {
    GPU.get_or_init(|| {
        GpuRenderer::new()
            .map(Mutex::new)
            .map_err(|e| e.to_string())
    })
}

/// Run `f` with the renderer the flag value `choice` names (`cpu`, `gpu`
/// or `auto`; anything else is taken as `auto`). `Err(reason)` only for
/// `gpu` when no GPU renderer can be opened.
///
/// `f` runs a second time, on the CPU, when a GPU render inside it failed;
/// it must then start afresh (e.g. drop what it cached from the GPU).
pub fn with_renderer<R>(
    choice: &str,
    mut f: impl FnMut(&mut dyn IdRenderer) -> R,
) -> Result<R, String> {
    if choice == "cpu" {
        return Ok(f(&mut CpuRenderer));
    }
    match gpu() {
        Ok(g) => {
            // A panic in another thread's render leaves the renderer as
            // it was between calls: keep using it.
            let mut r = g.lock().unwrap_or_else(|p| p.into_inner());
            if choice != "gpu" && r.is_software() {
                drop(r);
                return Ok(f(&mut CpuRenderer));
            }
            let before = r.failures();
            let out = f(&mut *r);
            if r.failures() == before {
                return Ok(out);
            }
            drop(r);
            FELL_BACK.call_once(|| {
                eprintln!("% envision: a GPU render failed; rendering on the CPU");
            });
            Ok(f(&mut CpuRenderer))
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
        Ok(g) => {
            let software = g.lock().unwrap_or_else(|p| p.into_inner()).is_software();
            Ok(if choice != "gpu" && software {
                "cpu"
            } else {
                "gpu"
            })
        }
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
        let hardware = matches!(super::gpu(), Ok(g) if !g.lock().unwrap_or_else(|p| p.into_inner()).is_software());
        assert_eq!(auto, if hardware { "gpu" } else { "cpu" });
        assert_eq!(resolved("auto"), Ok(auto));
    }
}
