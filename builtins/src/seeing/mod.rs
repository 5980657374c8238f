//! Seeing: off-screen id-buffer rendering, and the visibility and occlusion
//! it decides.
//!
//! CRAM decides whether the robot sees an object by rendering the scene
//! with one flat colour (an id) per object and counting pixels. A
//! [`scene::Scene`] lists what can be seen (every body with geometry, each
//! with an id), a [`camera::Camera`] says from where (a pinhole in ROS's
//! optical frame), and an [`IdRenderer`] turns the two into an
//! [`image::IdImage`]: one id and one depth per pixel. Two renderers
//! implement it and must agree within a few border pixels: a ray caster on
//! the CPU over parry's shapes, and a rasteriser on the GPU with wgpu.

pub mod backend;
pub mod camera;
pub mod gpu;
pub mod image;
pub mod predicates;
pub mod raycast;
pub mod scene;
pub mod tessellate;
pub mod visibility;

use camera::Camera;
use image::{IdImage, PixelRect};
use scene::Scene;

/// Something that renders id buffers.
///
/// Conventions both back ends keep (so that their pixel counts agree):
/// pixel `(u, v)` is sampled at its centre `(u + 0.5, v + 0.5)`, `v` grows
/// downwards; a surface point is drawn when its depth along the optical
/// axis lies in `[near, far]` (geometry nearer than `near` is clipped away,
/// so what lies behind it shows); faces are not culled (the inside of a
/// cut-open body is seen); the nearest surface wins, ties to the lower id.
pub trait IdRenderer: Send {
    /// Render the ids of `scene` seen by `cam`. With a `window`, only the
    /// pixels inside it need be rendered; the others are left empty (id 0).
    fn render_ids(&mut self, scene: &Scene, cam: &Camera, window: Option<PixelRect>) -> IdImage;

    /// [`IdRenderer::render_ids`], or why it could not render (a GPU
    /// device lost, out of memory, a camera bigger than the device's
    /// textures): the caller can then render with another back end. A
    /// renderer that cannot fail keeps this default.
    fn try_render_ids(
        &mut self,
        scene: &Scene,
        cam: &Camera,
        window: Option<PixelRect>,
    ) -> Result<IdImage, String> {
        Ok(self.render_ids(scene, cam, window))
    }

    /// Render the ids of `scene` inside `window` into `img` (an image of
    /// the camera's size): every pixel of the window is set (id 0 and
    /// infinite depth where nothing is seen), the others are left as they
    /// are. The default renders and copies the window; a back end may
    /// write in place (no whole image allocated per call).
    fn render_into(&mut self, scene: &Scene, cam: &Camera, window: PixelRect, img: &mut IdImage) {
        let r = self.render_ids(scene, cam, Some(window));
        if (r.width, r.height) != (img.width, img.height) {
            return;
        }
        let w = img.width as usize;
        for v in window.y0..window.y1.min(img.height) {
            let a = v as usize * w + window.x0.min(img.width) as usize;
            let b = v as usize * w + window.x1.min(img.width) as usize;
            img.ids[a..b].copy_from_slice(&r.ids[a..b]);
            img.depth[a..b].copy_from_slice(&r.depth[a..b]);
        }
    }

    /// How many pixels inside `window` show a body of `scene` (a solo
    /// render's pixel count). The default renders and counts; a back end
    /// may count without building a whole image.
    fn count_ids(&mut self, scene: &Scene, cam: &Camera, window: PixelRect) -> usize {
        let img = self.render_ids(scene, cam, Some(window));
        let w = img.width as usize;
        (window.y0..window.y1.min(img.height))
            .map(|v| {
                let row = &img.ids[v as usize * w..(v as usize + 1) * w];
                row[window.x0.min(img.width) as usize..window.x1.min(img.width) as usize]
                    .iter()
                    .filter(|&&i| i != image::BACKGROUND)
                    .count()
            })
            .sum()
    }

    /// The two numbers CRAM's full render gives about one target (the
    /// items `mask` marks by id) inside `window`, worked out without
    /// rendering the whole window of the scene, or `None` where the back
    /// end has no cheaper way than the full render (a rasteriser draws
    /// everything anyway; the caller then renders, and caches, the window).
    fn target_pixels(
        &mut self,
        _scene: &Scene,
        _mask: &[bool],
        _cam: &Camera,
        _window: PixelRect,
    ) -> Option<visibility::TargetPixels> {
        None
    }

    /// Do at least `need` pixels inside `window` show the target (the
    /// items `mask` marks) in the full render, that is, is the `seen` of
    /// [`IdRenderer::target_pixels`] at least `need`? A back end may settle
    /// it without counting every pixel (`visible/2,3` asks only this);
    /// `None` where it has no quicker way than the whole count.
    fn target_reaches(
        &mut self,
        _scene: &Scene,
        _mask: &[bool],
        _cam: &Camera,
        _window: PixelRect,
        _need: usize,
    ) -> Option<bool> {
        None
    }

    /// Is the item `cover` among the items that cover the target (the
    /// `covering` of [`IdRenderer::target_pixels`])? `occluding/3,4` with
    /// both objects given asks only this; `None` where the back end has no
    /// quicker way than the whole answer.
    fn target_covered_by(
        &mut self,
        _scene: &Scene,
        _mask: &[bool],
        _cover: u32,
        _cam: &Camera,
        _window: PixelRect,
    ) -> Option<bool> {
        None
    }

    /// A short name for messages and benchmarks (`cpu`, `gpu`).
    fn name(&self) -> &'static str;
}
