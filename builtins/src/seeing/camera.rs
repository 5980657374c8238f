//! The pinhole camera of the id renders.
//!
//! A camera is a pose of its optical frame in the world (as in ROS: z
//! forward, x right, y down) and the intrinsics of the `camera` flag:
//! width and height in pixels, the vertical field of view, and the near and
//! far clipping distances (depth along z). Pixels are square, so the
//! horizontal field of view follows from the aspect ratio.

use crate::pose::Pose;
use rapier3d::glamx::{DMat3, DQuat, DVec3};

/// A pinhole camera.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Camera {
    /// The optical frame in the world: z forward, x right, y down.
    pub pose: Pose,
    /// Image width, pixels.
    pub width: u32,
    /// Image height, pixels.
    pub height: u32,
    /// Vertical field of view, radians.
    pub vfov: f64,
    /// Near clipping depth, metres.
    pub near: f64,
    /// Far clipping depth, metres.
    pub far: f64,
}

impl Camera {
    /// The camera the `camera` physics flag describes, `(Width, Height,
    /// VerticalFov, Near, Far)` (validated by `set_physics_flag/2`), at
    /// `pose`.
    pub fn from_flag(pose: Pose, flag: (i64, i64, f64, f64, f64)) -> Camera {
        let (w, h, vfov, near, far) = flag;
        Camera {
            pose,
            width: w.clamp(1, u32::MAX as i64) as u32,
            height: h.clamp(1, u32::MAX as i64) as u32,
            vfov,
            near,
            far,
        }
    }

    /// CRAM's camera (the `camera` flag's default): 320x200 pixels, a 50
    /// degree vertical field of view, depths 0.1 to 10 m, at `pose`.
    pub fn cram(pose: Pose) -> Camera {
        Camera {
            pose,
            width: 320,
            height: 200,
            vfov: 50f64.to_radians(),
            near: 0.1,
            far: 10.0,
        }
    }

    /// The focal length in pixels.
    pub fn focal(&self) -> f64 {
        (self.height as f64 / 2.0) / (self.vfov / 2.0).tan()
    }

    /// The direction through continuous image point `(x, y)` in the camera
    /// frame, scaled so that its z is 1 (a point at depth `d` along it is
    /// `d * dir`).
    pub fn dir_cam(&self, x: f64, y: f64) -> DVec3 {
        let f = self.focal();
        DVec3::new(
            (x - self.width as f64 / 2.0) / f,
            (y - self.height as f64 / 2.0) / f,
            1.0,
        )
    }

    /// The ray through the centre of pixel `(u, v)`: its origin (the
    /// camera's centre) and its direction in the world, scaled so that a
    /// step of 1 is a step of 1 m in depth.
    pub fn pixel_ray(&self, u: u32, v: u32) -> (DVec3, DVec3) {
        let d = self.dir_cam(u as f64 + 0.5, v as f64 + 0.5);
        (self.pose.t, self.pose.q * d)
    }

    /// Where a world point lands: continuous image coordinates `(x, y)`
    /// and its depth, or `None` when it is not in front of the camera.
    pub fn project(&self, p: DVec3) -> Option<(f64, f64, f64)> {
        let c = self.pose.inverse().apply(p);
        if c.z <= 1e-9 {
            return None;
        }
        let f = self.focal();
        Some((
            c.x / c.z * f + self.width as f64 / 2.0,
            c.y / c.z * f + self.height as f64 / 2.0,
            c.z,
        ))
    }

    /// The same camera moved to `pose`.
    pub fn at(&self, pose: Pose) -> Camera {
        Camera { pose, ..*self }
    }
}

/// The optical frame at `eye` looking at `target`, rolled so that image
/// "up" (-y) is as close to the world's +z as it can be (a camera looking
/// straight down or up uses world +x as up instead).
pub fn looking_at(eye: DVec3, target: DVec3) -> Pose {
    let z = (target - eye).normalize_or(DVec3::X);
    let up = if z.cross(DVec3::Z).length() < 1e-6 {
        DVec3::X
    } else {
        DVec3::Z
    };
    // x right = forward x up; y down = forward x right.
    let x = z.cross(up).normalize();
    let y = z.cross(x);
    let q = DQuat::from_mat3(&DMat3::from_cols(x, y, z));
    Pose::new(eye, q)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cam(pose: Pose) -> Camera {
        Camera::cram(pose)
    }

    #[test]
    fn looking_at_points_z_at_target_with_y_down() {
        let p = looking_at(DVec3::new(0.0, 0.0, 1.0), DVec3::new(2.0, 0.0, 1.0));
        let z = p.q * DVec3::Z;
        let y = p.q * DVec3::Y;
        assert!((z - DVec3::X).length() < 1e-9);
        assert!((y - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-9);
        // x right of a camera looking along +x with z up is -y.
        assert!((p.q * DVec3::X - DVec3::new(0.0, -1.0, 0.0)).length() < 1e-9);
    }

    #[test]
    fn project_inverts_pixel_ray() {
        let c = cam(looking_at(
            DVec3::new(1.0, 2.0, 1.5),
            DVec3::new(0.0, 0.0, 0.5),
        ));
        let (o, d) = c.pixel_ray(40, 170);
        let (x, y, z) = c.project(o + d * 2.5).unwrap();
        assert!((x - 40.5).abs() < 1e-9 && (y - 170.5).abs() < 1e-9);
        assert!((z - 2.5).abs() < 1e-9);
        assert!(c.project(o - d).is_none());
    }

    #[test]
    fn vertical_fov_spans_the_image_height() {
        let c = cam(Pose::IDENTITY);
        let top = c.dir_cam(160.0, 0.0);
        assert!((top.y.atan2(top.z).abs() - 25f64.to_radians()).abs() < 1e-12);
    }
}
