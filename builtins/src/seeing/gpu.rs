//! The GPU id renderer: the scene's triangles rasterised with wgpu into an
//! off-screen id buffer.
//!
//! It keeps the conventions of [`IdRenderer`] so that its pixel counts
//! agree with the CPU ray caster's:
//! - the projection is camera.rs's pinhole exactly: square pixels, focal
//!   length from the vertical field of view, principal point at the image
//!   centre, the optical frame (z forward, x right, y down) mapped to
//!   wgpu's clip space; the rasteriser samples pixel centres, row 0 at the
//!   top, as the ray caster does;
//! - depth is reversed (near maps to 1, far to 0, compare `Greater`) for
//!   precision, and wgpu's clip volume `0 <= z <= w` is exactly
//!   `near <= depth <= far`: nearer geometry is clipped away, not drawn;
//! - no face culling; items are drawn in id order and a fragment must be
//!   strictly nearer to replace one, so an exact tie goes to the lower id;
//! - a `window` is drawn alone: the projection maps it onto the viewport
//!   of a target of its size (rounded up to a power of two), so only its
//!   pixels are cleared, shaded and read back (on lavapipe a 40x40 window
//!   of a 320x200 camera takes 0.3 ms where the whole image takes 0.5).
//!
//! One colour target, `Rg32Uint`, holds the id and the bits of the depth
//! along the optical axis (interpolated perspective-correctly from the
//! vertices' view depth, so no depth-buffer inversion is needed); a
//! `Depth32Float` target does the depth test.
//!
//! Device, pipeline, textures, the read-back buffer and the meshes stay
//! alive across renders: a mesh is tessellated and uploaded once per shape
//! (keyed on its `Arc`, see [`tessellate::shape_key`]), and a render
//! uploads only one model-view-projection matrix and an id per part.
//! Matrices are composed in f64 relative to the camera, then rounded to
//! f32, so far-from-origin worlds keep their precision.
//!
//! With no adapter or device, [`GpuRenderer::new`] says why (in a few
//! milliseconds where no driver is installed); a failure while rendering
//! (device lost, validation or memory error) is an `Err` from
//! [`IdRenderer::try_render_ids`], never a panic.

use super::camera::Camera;
use super::image::{IdImage, PixelRect, BACKGROUND};
use super::scene::Scene;
use super::tessellate;
use super::IdRenderer;
use crate::pose::Pose;
use crate::world::shapes::{self, Bbox};
use rapier3d::glamx::{DMat4, DVec4};
use rapier3d::parry::shape::SharedShape;
use rustc_hash::FxHashMap;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, Mutex};
use std::time::Duration;

const SHADER: &str = r#"
struct VsOut {
    @builtin(position) pos: vec4<f32>,
    @location(0) depth: f32,
    @location(1) @interpolate(flat) id: u32,
};

@vertex
fn vs(
    @location(0) p: vec3<f32>,
    @location(1) c0: vec4<f32>,
    @location(2) c1: vec4<f32>,
    @location(3) c2: vec4<f32>,
    @location(4) c3: vec4<f32>,
    @location(5) id: u32,
) -> VsOut {
    let clip = mat4x4<f32>(c0, c1, c2, c3) * vec4<f32>(p, 1.0);
    var out: VsOut;
    out.pos = clip;
    out.depth = clip.w;
    out.id = id;
    return out;
}

@fragment
fn fs(v: VsOut) -> @location(0) vec2<u32> {
    return vec2<u32>(v.id, bitcast<u32>(v.depth));
}
"#;

/// Bytes per instance: a column-major 4x4 f32 matrix, the id, padding.
const INSTANCE_BYTES: u64 = 80;
/// Bytes per pixel of the colour target (id, depth bits).
const PIXEL_BYTES: u32 = 8;
/// How long a render may wait for the device before it is given up.
const WAIT: Duration = Duration::from_secs(20);

/// A shape's triangles on the device.
struct GpuMesh {
    /// Holds the shape so that its address (the key) is not reused.
    shape: SharedShape,
    /// `None` for a shape with no triangles.
    buffers: Option<(wgpu::Buffer, wgpu::Buffer, u32)>,
}

/// The render targets for one size.
struct Targets {
    color: wgpu::Texture,
    color_view: wgpu::TextureView,
    depth_view: wgpu::TextureView,
    readback: wgpu::Buffer,
}

/// The wgpu renderer: device, pipeline and buffers kept alive across calls.
pub struct GpuRenderer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    pipeline: wgpu::RenderPipeline,
    adapter: String,
    software: bool,
    max_dim: u32,
    meshes: FxHashMap<usize, GpuMesh>,
    sweep_at: usize,
    instances: Option<(wgpu::Buffer, u64)>,
    /// Targets by size: the image's, and power-of-two sizes for windows.
    targets: FxHashMap<(u32, u32), Targets>,
    /// The first error no scope caught (set by the device's handler).
    uncaptured: Arc<Mutex<Option<String>>>,
    lost: Arc<AtomicBool>,
    /// Renders that failed (the caller re-renders on the CPU).
    failures: u64,
    /// Scratch: the instance bytes of a render and its draws.
    scratch: Vec<u8>,
    draws: Vec<usize>,
}

/// How much an adapter is preferred (lower first): real GPUs before
/// software ones, Vulkan before GL.
fn rank(info: &wgpu::AdapterInfo) -> (u8, u8) {
    let kind = match info.device_type {
        wgpu::DeviceType::DiscreteGpu => 0,
        wgpu::DeviceType::IntegratedGpu => 1,
        wgpu::DeviceType::VirtualGpu => 2,
        wgpu::DeviceType::Other => 3,
        wgpu::DeviceType::Cpu => 4,
    };
    let backend = match info.backend {
        wgpu::Backend::Vulkan => 0,
        _ => 1,
    };
    (kind, backend)
}

/// Why no GPU renderer could be opened.
#[derive(Clone, Debug, PartialEq)]
pub enum OpenError {
    /// The machine has no Vulkan or GL adapter at all, not even Mesa's
    /// software one: the only reason a GPU test may skip in CI.
    NoAdapter,
    /// An adapter exists but gave no device or no pipeline.
    Failed(String),
}

impl std::fmt::Display for OpenError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            OpenError::NoAdapter => write!(f, "no GPU adapter (neither Vulkan nor GL) was found"),
            OpenError::Failed(e) => f.write_str(e),
        }
    }
}

/// Mesa's Vulkan and EGL loaders complain on stderr ("XDG_RUNTIME_DIR is
/// invalid or not set") when a GPU is opened on a machine without a
/// desktop session. They need only a folder: give them the temporary one
/// when none is set. Call it before other threads start (the binary does,
/// first thing; tests and benches before opening a GPU), since it sets an
/// environment variable.
pub fn quiet_mesa_loaders() {
    if std::env::var_os("XDG_RUNTIME_DIR").is_none() {
        std::env::set_var("XDG_RUNTIME_DIR", std::env::temp_dir());
    }
}

impl GpuRenderer {
    /// Open an adapter and a device, or say why not. Vulkan and GL are
    /// tried (`WGPU_BACKEND` overrides); a real GPU is preferred to a
    /// software one (Mesa's lavapipe or llvmpipe).
    pub fn new() -> Result<GpuRenderer, OpenError> {
        let desc = wgpu::InstanceDescriptor {
            backends: wgpu::Backends::VULKAN | wgpu::Backends::GL,
            ..wgpu::InstanceDescriptor::new_without_display_handle()
        }
        .with_env();
        let instance = wgpu::Instance::new(desc);
        let mut adapters = pollster::block_on(instance.enumerate_adapters(wgpu::Backends::all()));
        adapters.sort_by_key(|a| rank(&a.get_info()));
        let adapter = adapters.into_iter().next().ok_or(OpenError::NoAdapter)?;
        let info = adapter.get_info();
        let limits = adapter.limits();
        let (device, queue) = pollster::block_on(adapter.request_device(&wgpu::DeviceDescriptor {
            label: Some("envision ids"),
            required_limits: limits.clone(),
            ..Default::default()
        }))
        .map_err(|e| OpenError::Failed(format!("GPU adapter {}: no device: {e}", info.name)))?;

        let uncaptured = Arc::new(Mutex::new(None));
        let slot = uncaptured.clone();
        device.on_uncaptured_error(Arc::new(move |e: wgpu::Error| {
            if let Ok(mut s) = slot.lock() {
                s.get_or_insert_with(|| e.to_string());
            }
        }));
        let lost = Arc::new(AtomicBool::new(false));
        let flag = lost.clone();
        device.set_device_lost_callback(move |_, _| flag.store(true, Ordering::SeqCst));

        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let pipeline = pipeline(&device);
        if let Some(e) = pollster::block_on(scope.pop()) {
            return Err(OpenError::Failed(format!(
                "GPU adapter {}: no pipeline: {e}",
                info.name
            )));
        }
        Ok(GpuRenderer {
            device,
            queue,
            pipeline,
            adapter: format!("{} ({:?})", info.name, info.backend),
            software: info.device_type == wgpu::DeviceType::Cpu,
            max_dim: limits.max_texture_dimension_2d,
            meshes: FxHashMap::default(),
            sweep_at: 256,
            instances: None,
            targets: FxHashMap::default(),
            uncaptured,
            lost,
            failures: 0,
            scratch: Vec::new(),
            draws: Vec::new(),
        })
    }

    /// The adapter as wgpu reports it, with its back end, e.g.
    /// `llvmpipe (LLVM 15.0.6, 256 bits) (Vulkan)`.
    pub fn adapter(&self) -> &str {
        &self.adapter
    }

    /// Is the adapter a software rasteriser (Mesa's lavapipe or llvmpipe)?
    /// On a few CPU cores it is slower than the ray caster (BENCHMARKS.md).
    pub fn is_software(&self) -> bool {
        self.software
    }

    /// How many renders have failed since the renderer opened: a caller
    /// that sees this grow during its work redoes the work on the CPU.
    pub fn failures(&self) -> u64 {
        self.failures
    }

    /// How many shapes have triangles on the device.
    pub fn cached_meshes(&self) -> usize {
        self.meshes.len()
    }

    /// How many parts the last render drew (the others were outside the
    /// view or its window).
    pub fn last_draws(&self) -> usize {
        self.draws.len()
    }

    /// The mesh of `shape`, tessellated and uploaded on first sight.
    fn mesh(&mut self, shape: &SharedShape) -> usize {
        let key = tessellate::shape_key(shape);
        if !self.meshes.contains_key(&key) {
            if self.meshes.len() >= self.sweep_at {
                // Forget the shapes no world holds any more.
                self.meshes.retain(|_, m| Arc::strong_count(&m.shape.0) > 1);
                self.sweep_at = (self.meshes.len() * 2).max(256);
            }
            let buffers = tessellate::shape_mesh(&*shape.0).map(|m| {
                use wgpu::util::DeviceExt;
                let v = self
                    .device
                    .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("vertices"),
                        contents: &bytes_f32(m.vertices.as_flattened()),
                        usage: wgpu::BufferUsages::VERTEX,
                    });
                let i = self
                    .device
                    .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                        label: Some("indices"),
                        contents: &bytes_u32(&m.indices),
                        usage: wgpu::BufferUsages::INDEX,
                    });
                (v, i, m.indices.len() as u32)
            });
            self.meshes.insert(
                key,
                GpuMesh {
                    shape: shape.clone(),
                    buffers,
                },
            );
        }
        key
    }

    /// Targets of `width` x `height`, made on first use of the size.
    fn targets(&mut self, width: u32, height: u32) {
        if self.targets.contains_key(&(width, height)) {
            return;
        }
        if self.targets.len() >= 16 {
            // Camera sizes changed many times: start again.
            self.targets.clear();
        }
        let size = wgpu::Extent3d {
            width,
            height,
            depth_or_array_layers: 1,
        };
        let texture = |format, usage, label| {
            self.device.create_texture(&wgpu::TextureDescriptor {
                label: Some(label),
                size,
                mip_level_count: 1,
                sample_count: 1,
                dimension: wgpu::TextureDimension::D2,
                format,
                usage,
                view_formats: &[],
            })
        };
        let color = texture(
            wgpu::TextureFormat::Rg32Uint,
            wgpu::TextureUsages::RENDER_ATTACHMENT | wgpu::TextureUsages::COPY_SRC,
            "ids",
        );
        let depth = texture(
            wgpu::TextureFormat::Depth32Float,
            wgpu::TextureUsages::RENDER_ATTACHMENT,
            "depth",
        );
        let readback = self.device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("readback"),
            size: padded_row(width) as u64 * height as u64,
            usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            mapped_at_creation: false,
        });
        self.targets.insert(
            (width, height),
            Targets {
                color_view: color.create_view(&Default::default()),
                depth_view: depth.create_view(&Default::default()),
                color,
                readback,
            },
        );
    }

    /// The instance buffer, grown to hold `bytes`.
    fn instance_buffer(&mut self, bytes: u64) -> &wgpu::Buffer {
        let fits = matches!(&self.instances, Some((_, cap)) if *cap >= bytes);
        if !fits {
            let cap = bytes.next_power_of_two().max(64 * INSTANCE_BYTES);
            let b = self.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some("instances"),
                size: cap,
                usage: wgpu::BufferUsages::VERTEX | wgpu::BufferUsages::COPY_DST,
                mapped_at_creation: false,
            });
            self.instances = Some((b, cap));
        }
        &self.instances.as_ref().expect("instances were just made").0
    }

    /// Render, or say why not.
    fn render(
        &mut self,
        scene: &Scene,
        cam: &Camera,
        window: Option<PixelRect>,
    ) -> Result<IdImage, String> {
        if self.lost.load(Ordering::SeqCst) {
            return Err("the GPU device was lost".into());
        }
        // An error left over from an earlier call is not this render's.
        if let Ok(mut s) = self.uncaptured.lock() {
            s.take();
        }
        let (w, h) = (cam.width, cam.height);
        let mut img = IdImage::new(w, h);
        if w == 0 || h == 0 {
            return Ok(img);
        }
        if w > self.max_dim || h > self.max_dim {
            return Err(format!(
                "a {w}x{h} image is bigger than the GPU's {0}x{0} textures",
                self.max_dim
            ));
        }
        let r = match window {
            Some(r) => PixelRect {
                x0: r.x0.min(w),
                y0: r.y0.min(h),
                x1: r.x1.min(w),
                y1: r.y1.min(h),
            },
            None => PixelRect {
                x0: 0,
                y0: 0,
                x1: w,
                y1: h,
            },
        };
        if r.is_empty() {
            return Ok(img);
        }

        // One matrix and id per drawn part, in id order.
        let proj = projection(cam, &r);
        let view = cam.pose.inverse();
        self.scratch.clear();
        self.draws.clear();
        for (k, item) in scene.items.iter().enumerate() {
            let id = k as u32 + 1;
            for part in &item.geometry.parts {
                if outside(cam, &view, &r, &shapes::part_box(part, &item.pose)) {
                    continue;
                }
                let key = self.mesh(&part.shape);
                if self.meshes[&key].buffers.is_none() {
                    continue;
                }
                let mv = view.compose(&item.pose.compose(&part.local));
                let m = proj * DMat4::from_rotation_translation(mv.q, mv.t);
                for x in m.as_mat4().to_cols_array() {
                    self.scratch.extend_from_slice(&x.to_le_bytes());
                }
                self.scratch.extend_from_slice(&id.to_le_bytes());
                self.scratch.extend_from_slice(&[0; 12]);
                self.draws.push(key);
            }
        }

        let scope = self.device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = self.device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        let bytes = self.scratch.len() as u64;
        if bytes > 0 {
            self.instance_buffer(bytes);
        }
        // The window is drawn into the corner of a target of its own size
        // rounded up to a power of two (clearing and copying a whole
        // 320x200 target costs more than a small window's triangles).
        let (rw, rh) = (r.x1 - r.x0, r.y1 - r.y0);
        let size = (
            rw.next_power_of_two().max(16).min(w),
            rh.next_power_of_two().max(16).min(h),
        );
        self.targets(size.0, size.1);
        let t = &self.targets[&size];
        let mut enc = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor { label: Some("ids") });
        {
            let mut pass = enc.begin_render_pass(&wgpu::RenderPassDescriptor {
                label: Some("ids"),
                color_attachments: &[Some(wgpu::RenderPassColorAttachment {
                    view: &t.color_view,
                    depth_slice: None,
                    resolve_target: None,
                    ops: wgpu::Operations {
                        load: wgpu::LoadOp::Clear(wgpu::Color::TRANSPARENT),
                        store: wgpu::StoreOp::Store,
                    },
                })],
                depth_stencil_attachment: Some(wgpu::RenderPassDepthStencilAttachment {
                    view: &t.depth_view,
                    depth_ops: Some(wgpu::Operations {
                        load: wgpu::LoadOp::Clear(0.0),
                        store: wgpu::StoreOp::Discard,
                    }),
                    stencil_ops: None,
                }),
                timestamp_writes: None,
                occlusion_query_set: None,
                multiview_mask: None,
            });
            pass.set_pipeline(&self.pipeline);
            pass.set_viewport(0.0, 0.0, rw as f32, rh as f32, 0.0, 1.0);
            pass.set_scissor_rect(0, 0, rw, rh);
            if let Some((inst, _)) = &self.instances {
                self.queue.write_buffer(inst, 0, &self.scratch);
                for (n, key) in self.draws.iter().enumerate() {
                    let Some((v, i, count)) = &self.meshes[key].buffers else {
                        continue;
                    };
                    let off = n as u64 * INSTANCE_BYTES;
                    pass.set_vertex_buffer(0, v.slice(..));
                    pass.set_vertex_buffer(1, inst.slice(off..off + INSTANCE_BYTES));
                    pass.set_index_buffer(i.slice(..), wgpu::IndexFormat::Uint32);
                    pass.draw_indexed(0..*count, 0, 0..1);
                }
            }
        }
        let row = padded_row(rw);
        enc.copy_texture_to_buffer(
            wgpu::TexelCopyTextureInfo {
                texture: &t.color,
                mip_level: 0,
                origin: wgpu::Origin3d::ZERO,
                aspect: wgpu::TextureAspect::All,
            },
            wgpu::TexelCopyBufferInfo {
                buffer: &t.readback,
                layout: wgpu::TexelCopyBufferLayout {
                    offset: 0,
                    bytes_per_row: Some(row),
                    rows_per_image: Some(rh),
                },
            },
            wgpu::Extent3d {
                width: rw,
                height: rh,
                depth_or_array_layers: 1,
            },
        );
        let index = self.queue.submit([enc.finish()]);
        let used = row as u64 * rh as u64;
        let slice = t.readback.slice(..used);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| {
            let _ = tx.send(r);
        });
        let polled = self.device.poll(wgpu::PollType::Wait {
            submission_index: Some(index),
            timeout: Some(WAIT),
        });
        let oom = pollster::block_on(oom.pop());
        let invalid = pollster::block_on(scope.pop());
        let mapped = rx.try_recv();
        let res = (|| {
            if let Some(e) = invalid.or(oom) {
                return Err(format!("GPU render failed: {e}"));
            }
            if let Some(e) = self.uncaptured.lock().ok().and_then(|mut s| s.take()) {
                return Err(format!("GPU render failed: {e}"));
            }
            polled.map_err(|e| format!("GPU render failed: {e}"))?;
            match &mapped {
                Ok(Ok(())) => {}
                Ok(Err(e)) => return Err(format!("GPU read-back failed: {e}")),
                Err(_) => return Err("GPU read-back did not complete".into()),
            }
            let data = slice
                .get_mapped_range()
                .map_err(|e| format!("GPU read-back failed: {e}"))?;
            for y in 0..rh {
                let src = &data[(y * row) as usize..][..(rw * PIXEL_BYTES) as usize];
                let base = (r.y0 + y) as usize * w as usize + r.x0 as usize;
                for (x, px) in src.chunks_exact(PIXEL_BYTES as usize).enumerate() {
                    let id = u32::from_le_bytes([px[0], px[1], px[2], px[3]]);
                    if id != BACKGROUND {
                        img.ids[base + x] = id;
                        img.depth[base + x] =
                            f32::from_bits(u32::from_le_bytes([px[4], px[5], px[6], px[7]]));
                    }
                }
            }
            Ok(())
        })();
        // Mapped, or still pending (unmapping cancels it): either way the
        // buffer must be free for the next render.
        if !matches!(mapped, Ok(Err(_))) {
            t.readback.unmap();
        }
        res?;
        Ok(img)
    }
}

/// Can nothing in `b` (a part's world box) be drawn inside `rect`? True
/// when the box lies wholly nearer than `near`, beyond `far`, or (all in
/// front of the camera) projects wholly to one side of the rectangle. The
/// box is loosened by 2 mm and 0.1% first: the tessellated shape stands
/// out of the exact one by under that. Triangles cost even when they fall
/// outside the image (a software rasteriser sets each one up), so the
/// renderer skips such parts.
fn outside(cam: &Camera, view: &Pose, rect: &PixelRect, b: &Bbox) -> bool {
    if b.is_empty() {
        return true;
    }
    let b = b.loosened(2e-3 + 1e-3 * (b.max - b.min).max_element());
    let f = cam.focal();
    let (cx, cy) = (cam.width as f64 / 2.0, cam.height as f64 / 2.0);
    let (mut near, mut far) = (true, true);
    let (mut left, mut right, mut above, mut below) = (true, true, true, true);
    let mut projectable = true;
    for i in 0..8 {
        let p = rapier3d::glamx::DVec3::new(
            if i & 1 == 0 { b.min.x } else { b.max.x },
            if i & 2 == 0 { b.min.y } else { b.max.y },
            if i & 4 == 0 { b.min.z } else { b.max.z },
        );
        let c = view.apply(p);
        near &= c.z < cam.near;
        far &= c.z > cam.far;
        if c.z < cam.near * 0.5 {
            projectable = false;
            continue;
        }
        let (u, v) = (f * c.x / c.z + cx, f * c.y / c.z + cy);
        left &= u < rect.x0 as f64;
        right &= u > rect.x1 as f64;
        above &= v < rect.y0 as f64;
        below &= v > rect.y1 as f64;
    }
    near || far || (projectable && (left || right || above || below))
}

/// The bytes of a row of `width` pixels, padded to wgpu's 256-byte copy
/// alignment.
fn padded_row(width: u32) -> u32 {
    let a = wgpu::COPY_BYTES_PER_ROW_ALIGNMENT;
    (width * PIXEL_BYTES).div_ceil(a) * a
}

/// From the optical frame (x right, y down, z forward, metres) to wgpu's
/// clip space, with the pixel rectangle `r` of the image filling the
/// viewport: `x_ndc = 2 (u - x0) / (x1 - x0) - 1` with `u = f x / z + W/2`
/// (and likewise for y, flipped: wgpu's y is up, row 0 at the top),
/// `w = z`, and reversed depth `z_ndc = n (f - z) / (z (f - n))`: 1 at the
/// near plane, 0 at the far one. For the whole image, `x_ndc = 2 f x / (W
/// z)`.
fn projection(cam: &Camera, r: &PixelRect) -> DMat4 {
    let f = cam.focal();
    let (cx, cy) = (cam.width as f64 / 2.0, cam.height as f64 / 2.0);
    let (rw, rh) = ((r.x1 - r.x0) as f64, (r.y1 - r.y0) as f64);
    let (n, fa) = (cam.near, cam.far);
    let a = -n / (fa - n);
    let b = n * fa / (fa - n);
    DMat4::from_cols(
        DVec4::new(2.0 * f / rw, 0.0, 0.0, 0.0),
        DVec4::new(0.0, -2.0 * f / rh, 0.0, 0.0),
        DVec4::new(
            2.0 * (cx - r.x0 as f64) / rw - 1.0,
            1.0 - 2.0 * (cy - r.y0 as f64) / rh,
            a,
            1.0,
        ),
        DVec4::new(0.0, 0.0, b, 0.0),
    )
}

fn pipeline(device: &wgpu::Device) -> wgpu::RenderPipeline {
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("ids"),
        source: wgpu::ShaderSource::Wgsl(SHADER.into()),
    });
    let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
        label: Some("ids"),
        bind_group_layouts: &[],
        immediate_size: 0,
    });
    let vertex_attrs = wgpu::vertex_attr_array![0 => Float32x3];
    let instance_attrs = wgpu::vertex_attr_array![
        1 => Float32x4, 2 => Float32x4, 3 => Float32x4, 4 => Float32x4, 5 => Uint32
    ];
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some("ids"),
        layout: Some(&layout),
        vertex: wgpu::VertexState {
            module: &module,
            entry_point: Some("vs"),
            compilation_options: Default::default(),
            buffers: &[
                Some(wgpu::VertexBufferLayout {
                    array_stride: 12,
                    step_mode: wgpu::VertexStepMode::Vertex,
                    attributes: &vertex_attrs,
                }),
                Some(wgpu::VertexBufferLayout {
                    array_stride: INSTANCE_BYTES,
                    step_mode: wgpu::VertexStepMode::Instance,
                    attributes: &instance_attrs,
                }),
            ],
        },
        primitive: wgpu::PrimitiveState {
            topology: wgpu::PrimitiveTopology::TriangleList,
            cull_mode: None,
            ..Default::default()
        },
        depth_stencil: Some(wgpu::DepthStencilState {
            format: wgpu::TextureFormat::Depth32Float,
            depth_write_enabled: Some(true),
            depth_compare: Some(wgpu::CompareFunction::Greater),
            stencil: Default::default(),
            bias: Default::default(),
        }),
        multisample: Default::default(),
        fragment: Some(wgpu::FragmentState {
            module: &module,
            entry_point: Some("fs"),
            compilation_options: Default::default(),
            targets: &[Some(wgpu::ColorTargetState {
                format: wgpu::TextureFormat::Rg32Uint,
                blend: None,
                write_mask: wgpu::ColorWrites::ALL,
            })],
        }),
        multiview_mask: None,
        cache: None,
    })
}

fn bytes_f32(v: &[f32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

fn bytes_u32(v: &[u32]) -> Vec<u8> {
    v.iter().flat_map(|x| x.to_le_bytes()).collect()
}

impl IdRenderer for GpuRenderer {
    /// Renders, or on a GPU failure returns an empty image (and says so on
    /// stderr once); callers that can fall back use `try_render_ids`.
    fn render_ids(&mut self, scene: &Scene, cam: &Camera, window: Option<PixelRect>) -> IdImage {
        match self.render(scene, cam, window) {
            Ok(img) => img,
            Err(e) => {
                self.failures += 1;
                static SAID: AtomicBool = AtomicBool::new(false);
                if !SAID.swap(true, Ordering::SeqCst) {
                    eprintln!("envision: {e}");
                }
                IdImage::new(cam.width, cam.height)
            }
        }
    }

    fn try_render_ids(
        &mut self,
        scene: &Scene,
        cam: &Camera,
        window: Option<PixelRect>,
    ) -> Result<IdImage, String> {
        self.render(scene, cam, window)
    }

    fn name(&self) -> &'static str {
        "gpu"
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pose::Pose;
    use crate::seeing::camera::looking_at;
    use crate::seeing::scene::RenderItem;
    use crate::world::shapes::{primitive_part, Geometry, ShapeSpec};
    use crate::world::BodyId;
    use rapier3d::glamx::DVec3;

    fn renderer() -> Option<GpuRenderer> {
        quiet_mesa_loaders();
        match GpuRenderer::new() {
            Ok(r) => Some(r),
            Err(e) => {
                use std::io::Write;
                let _ = writeln!(std::io::stderr(), "skipped: {e}");
                None
            }
        }
    }

    fn item(k: usize, spec: ShapeSpec, pose: Pose) -> RenderItem {
        let part = primitive_part(&spec, &Pose::IDENTITY).expect("primitive");
        RenderItem {
            body: BodyId::Object(k),
            geometry: Arc::new(Geometry::new(vec![part])),
            pose,
            color: [1.0, 0.0, 0.0],
        }
    }

    /// Looking along +x from the origin.
    fn cam() -> Camera {
        Camera::cram(looking_at(DVec3::ZERO, DVec3::X))
    }

    /// Pixel centres `c + 0.5 - size/2` within `half` pixels of the centre.
    fn centred(size: u32, half: f64) -> usize {
        (0..size)
            .filter(|&c| (c as f64 + 0.5 - size as f64 / 2.0).abs() < half)
            .count()
    }

    #[test]
    fn a_cube_facing_the_camera_covers_the_pixels_its_face_projects_to() {
        let Some(mut r) = renderer() else { return };
        let c = cam();
        let s = Scene {
            items: vec![item(
                0,
                ShapeSpec::Box(0.2, 0.2, 0.2),
                Pose::from_xyz(2.0, 0.0, 0.0),
            )],
        };
        let img = r.try_render_ids(&s, &c, None).expect("render");
        // The front face at depth 1.9 spans 0.1 f / 1.9 pixels either side.
        let half = 0.1 * c.focal() / 1.9;
        assert_eq!(img.count(1), centred(320, half) * centred(200, half));
        assert_eq!(img.count(1) + img.count(0), 320 * 200);
        assert!((img.depth[100 * 320 + 160] - 1.9).abs() < 1e-5);
        assert_eq!(img.depth[0], f32::INFINITY);
    }

    #[test]
    fn the_near_plane_clips_and_what_is_behind_shows() {
        let Some(mut r) = renderer() else { return };
        let c = cam();
        let s = Scene {
            items: vec![
                // Wholly nearer than `near`, in front of everything.
                item(
                    0,
                    ShapeSpec::Box(0.05, 1.0, 1.0),
                    Pose::from_xyz(0.05, 0.0, 0.0),
                ),
                // A wall behind it.
                item(
                    1,
                    ShapeSpec::Box(0.1, 20.0, 20.0),
                    Pose::from_xyz(3.0, 0.0, 0.0),
                ),
                // Cut by the near plane: its far half is drawn from inside.
                item(
                    2,
                    ShapeSpec::Box(0.1, 0.02, 0.02),
                    Pose::from_xyz(0.1, 0.0, 0.0),
                ),
            ],
        };
        let img = r.try_render_ids(&s, &c, None).expect("render");
        assert_eq!(img.count(1), 0);
        assert!(img.count(3) > 0);
        assert_eq!(img.count(2) + img.count(3), 320 * 200);
        let d = img.depth[100 * 320 + 160];
        assert!((0.1..=0.15 + 1e-6).contains(&d), "{d}");
    }

    #[test]
    fn a_tie_goes_to_the_lower_id() {
        let Some(mut r) = renderer() else { return };
        let p = Pose::from_xyz(2.0, 0.1, 0.0);
        let s = Scene {
            items: vec![
                item(0, ShapeSpec::Sphere(0.3), p),
                item(1, ShapeSpec::Sphere(0.3), p),
            ],
        };
        let img = r.try_render_ids(&s, &cam(), None).expect("render");
        assert!(img.count(1) > 1000);
        assert_eq!(img.count(2), 0);
    }

    #[test]
    fn a_window_renders_only_its_pixels() {
        let Some(mut r) = renderer() else { return };
        let s = Scene {
            items: vec![item(
                0,
                ShapeSpec::Cylinder(0.5, 2.0),
                Pose::from_xyz(2.0, 0.0, 0.0),
            )],
        };
        let full = r.try_render_ids(&s, &cam(), None).expect("render");
        let rect = |x0, y0, x1, y1| PixelRect { x0, y0, x1, y1 };
        for win in [
            rect(150, 10, 400, 50),
            rect(0, 0, 1, 1),
            rect(319, 199, 320, 200),
            rect(37, 11, 250, 199),
            rect(100, 60, 140, 100),
        ] {
            let part = r.try_render_ids(&s, &cam(), Some(win)).expect("render");
            for v in 0..200 {
                for u in 0..320 {
                    let want = if win.contains(u, v) { full.id(u, v) } else { 0 };
                    assert_eq!(part.id(u, v), want, "{win:?}: ({u}, {v})");
                    if want != 0 {
                        let i = v as usize * 320 + u as usize;
                        assert!((part.depth[i] - full.depth[i]).abs() < 1e-5);
                    }
                }
            }
        }
        let inside = r
            .try_render_ids(&s, &cam(), Some(rect(150, 90, 170, 110)))
            .expect("render");
        assert_eq!(inside.count(1), 400);
        let none = PixelRect {
            x0: 10,
            y0: 10,
            x1: 10,
            y1: 20,
        };
        let empty = r.try_render_ids(&s, &cam(), Some(none)).expect("render");
        assert_eq!(empty.count(0), 320 * 200);
    }

    #[test]
    fn meshes_are_made_once_per_shape() {
        let Some(mut r) = renderer() else { return };
        let a = item(
            0,
            ShapeSpec::Box(0.2, 0.2, 0.2),
            Pose::from_xyz(2.0, 0.5, 0.0),
        );
        let mut b = a.clone();
        b.body = BodyId::Object(1);
        b.pose = Pose::from_xyz(2.0, -0.5, 0.0);
        let s = Scene { items: vec![a, b] };
        let one = r.try_render_ids(&s, &cam(), None).expect("render");
        assert_eq!(r.cached_meshes(), 1);
        let two = r.try_render_ids(&s, &cam(), None).expect("render");
        assert_eq!(r.cached_meshes(), 1);
        assert_eq!(one, two);
        assert!(one.count(1) > 0 && one.count(1) == one.count(2));
        // Another image size makes new targets and still agrees.
        let mut big = cam();
        big.width = 640;
        big.height = 400;
        let b2 = r.try_render_ids(&s, &big, None).expect("render");
        assert!(b2.count(1) > 3 * one.count(1));
    }

    #[test]
    fn parts_outside_the_view_are_not_drawn() {
        let Some(mut r) = renderer() else { return };
        let c = cam();
        let s = Scene {
            items: vec![
                // Behind the camera, beyond far, left of the image.
                item(0, ShapeSpec::Sphere(0.3), Pose::from_xyz(-2.0, 0.0, 0.0)),
                item(1, ShapeSpec::Sphere(0.3), Pose::from_xyz(11.0, 0.0, 0.0)),
                item(2, ShapeSpec::Sphere(0.3), Pose::from_xyz(1.0, 3.0, 0.0)),
                // Across the right edge (x right is world -y here).
                item(3, ShapeSpec::Sphere(0.3), Pose::from_xyz(2.0, -1.5, 0.0)),
            ],
        };
        let img = r.try_render_ids(&s, &c, None).expect("render");
        assert_eq!(r.last_draws(), 1);
        assert!(img.count(4) > 100);
        assert!((0..200).any(|v| img.id(319, v) == 4));
        // A window away from the ball draws nothing.
        let win = PixelRect {
            x0: 0,
            y0: 0,
            x1: 100,
            y1: 100,
        };
        r.try_render_ids(&s, &c, Some(win)).expect("render");
        assert_eq!(r.last_draws(), 0);
    }

    #[test]
    fn hundreds_of_bodies_each_show_under_their_own_id() {
        let Some(mut r) = renderer() else { return };
        // A 20x15 grid of 4 cm cubes 2 m ahead, 5 cm apart: 300 bodies,
        // more than the instance buffer first holds.
        let s = Scene {
            items: (0..300)
                .map(|k| {
                    let (i, j) = ((k % 20) as f64, (k / 20) as f64);
                    let p = Pose::from_xyz(2.0, 0.475 - 0.05 * i, 0.35 - 0.05 * j);
                    item(k, ShapeSpec::Box(0.04, 0.04, 0.04), p)
                })
                .collect(),
        };
        let img = r.try_render_ids(&s, &cam(), None).expect("render");
        assert_eq!(r.last_draws(), 300);
        let counts = img.counts();
        assert_eq!(counts.len(), 300);
        // Equal cubes at nearly equal depths, fronts 4.3 pixels wide: 4x4
        // to 5x5 pixels each, and a row or column more of side face for
        // the cubes off the axis.
        let (lo, hi) = (
            counts.values().min().unwrap(),
            counts.values().max().unwrap(),
        );
        assert!(*lo >= 16 && *hi <= 36, "{lo}..{hi}");
        // Cube k is the k-th from the top left, row by row (x right is
        // world -y, y down is world -z).
        let (u, v) = (0..320 * 200)
            .find(|&i| img.ids[i] == 1)
            .map(|i| (i % 320, i / 320))
            .unwrap();
        assert!(u < 160 && v < 100, "({u}, {v})");
    }

    #[test]
    fn render_ids_without_try_gives_an_empty_image_on_failure() {
        let Some(mut r) = renderer() else { return };
        let mut c = cam();
        c.width = r.max_dim + 1;
        c.height = 2;
        let s = Scene {
            items: vec![item(
                0,
                ShapeSpec::Sphere(0.3),
                Pose::from_xyz(2.0, 0.0, 0.0),
            )],
        };
        let img = r.render_ids(&s, &c, None);
        assert_eq!((img.width, img.height), (c.width, 2));
        assert_eq!(img.count(1), 0);
    }

    #[test]
    fn an_image_bigger_than_the_device_allows_is_an_error() {
        let Some(mut r) = renderer() else { return };
        let mut c = cam();
        c.width = r.max_dim + 1;
        c.height = 1;
        assert!(r.try_render_ids(&Scene::default(), &c, None).is_err());
        // And the renderer still works after it.
        let s = Scene {
            items: vec![item(
                0,
                ShapeSpec::Sphere(0.3),
                Pose::from_xyz(2.0, 0.0, 0.0),
            )],
        };
        assert!(r.try_render_ids(&s, &cam(), None).expect("render").count(1) > 0);
    }
}
