//! The GPU id renderer (wgpu). Placeholder until the wgpu back end lands:
//! `new()` reports that no GPU renderer is built, so `auto` uses the CPU.

use super::camera::Camera;
use super::image::{IdImage, PixelRect};
use super::scene::Scene;
use super::IdRenderer;

/// The wgpu renderer: device, pipeline and buffers kept alive across calls.
pub struct GpuRenderer {
    _private: (),
}

impl GpuRenderer {
    /// Open an adapter and a device, or say why not.
    pub fn new() -> Result<GpuRenderer, String> {
        Err("the wgpu renderer is not built into this version".into())
    }
}

impl IdRenderer for GpuRenderer {
    fn render_ids(&mut self, _: &Scene, cam: &Camera, _: Option<PixelRect>) -> IdImage {
        IdImage::new(cam.width, cam.height)
    }

    fn name(&self) -> &'static str {
        "gpu"
    }
}
