//! Pointing a camera: pan and tilt so that the optical axis (z of the
//! chain's tip frame, the ROS optical-frame convention) passes through a
//! point.
//!
//! Why iterative rather than the textbook `atan2` pair: on the PR2 (and
//! most heads) the camera sits off both axes (the wide stereo frame is
//! 0.07 m ahead of, 0.11 m above and 0.03 m beside the tilt joint), so the
//! angles that aim the axes' intersection are off by up to 7 degrees at a
//! metre; the
//! exact answer solves a small non-linear problem anyway. Each step here is
//! a damped least-squares step on the pointing error, the rotation that
//! turns the optical axis onto the direction to the target (its component
//! about the axis itself does not matter and is projected away); it
//! converges in a handful of steps from the current head pose. Limits are
//! respected by clamping; when the clamped solution still misses by more
//! than [`POINT_TOL`] (a target behind the PR2's pan range, or closer than
//! the camera's offset from the axes), the head cannot point there and the
//! answer is `None`. The solve is deterministic: it starts from the seed,
//! then from zero, then from a few fixed pan angles spread over the range.

use crate::kinematics::chain::Chain;
use crate::pose::Pose;
use rapier3d::glamx::DVec3;
use rapier3d::na::{Matrix3, Vector3};

/// Largest accepted angle between the optical axis and the direction to
/// the target, radians.
pub const POINT_TOL: f64 = 1e-3;

/// The angle between the chain tip's z axis and the direction from its
/// origin to `target` (pi when the target is at the origin).
pub fn pointing_error(chain: &Chain, base_world: &Pose, target: DVec3, q: &[f64]) -> f64 {
    let tip = chain.tip_pose(base_world, q);
    let z = tip.q * DVec3::Z;
    let d = target - tip.t;
    if d.length() < 1e-9 {
        return std::f64::consts::PI;
    }
    z.angle_between(d)
}

/// Pan/tilt (any 2-joint chain ending at a camera optical frame, z forward) so that the
/// optical axis passes through `target`; None if the limits forbid it.
pub fn point_at(chain: &Chain, base_world: &Pose, target: DVec3, seed: &[f64]) -> Option<Vec<f64>> {
    let n = chain.dof();
    if n == 0 || !target.is_finite() {
        return None;
    }
    let mut starts: Vec<Vec<f64>> = Vec::with_capacity(8);
    starts.push(
        (0..n)
            .map(|k| {
                seed.get(k)
                    .copied()
                    .filter(|v| v.is_finite())
                    .unwrap_or(0.0)
            })
            .collect(),
    );
    starts.push(vec![0.0; n]);
    // The first variable (the pan) spread over its range.
    let (lo, hi) = (chain.lower[0].max(-3.0), chain.upper[0].min(3.0));
    for f in [0.1, 0.3, 0.5, 0.7, 0.9] {
        let mut q = vec![0.0; n];
        q[0] = lo + (hi - lo) * f;
        starts.push(q);
    }
    let mut frames = vec![(DVec3::ZERO, DVec3::ZERO); chain.segs.len()];
    let mut cols = vec![DVec3::ZERO; n];
    for mut q in starts {
        chain.normalize(&mut q);
        let err = iterate(chain, base_world, target, &mut q, &mut frames, &mut cols);
        if err <= POINT_TOL {
            return Some(q);
        }
    }
    None
}

/// Damped least-squares steps on the pointing error from `q`; the error of
/// the final `q`.
fn iterate(
    chain: &Chain,
    base: &Pose,
    target: DVec3,
    q: &mut [f64],
    frames: &mut [(DVec3, DVec3)],
    cols: &mut [DVec3],
) -> f64 {
    for _ in 0..50 {
        let tip = chain.frames(base, q, frames);
        let z = tip.q * DVec3::Z;
        let d = target - tip.t;
        let len = d.length();
        if len < 1e-9 {
            return std::f64::consts::PI;
        }
        let d = d / len;
        let angle = z.angle_between(d);
        if angle < 1e-9 {
            break;
        }
        // The rotation taking z onto d.
        let axis = z.cross(d);
        let w = if axis.length() > 1e-12 {
            axis.normalize() * angle
        } else {
            // Exactly behind: any perpendicular axis.
            z.any_orthonormal_vector() * angle
        };
        for c in cols.iter_mut() {
            *c = DVec3::ZERO;
        }
        for (s, &(_, a)) in chain.segs.iter().zip(frames.iter()) {
            if !s.prismatic {
                // Rotation about the optical axis does not aim it.
                cols[s.var] += s.mult * (a - z * a.dot(z));
            }
        }
        let lambda = 1e-6 + 0.1 * angle * angle;
        let mut m = Matrix3::<f64>::identity() * lambda;
        for c in cols.iter() {
            let v = Vector3::new(c.x, c.y, c.z);
            m += v * v.transpose();
        }
        let Some(ch) = m.cholesky() else { break };
        let y = ch.solve(&Vector3::new(w.x, w.y, w.z));
        let mut moved = 0.0f64;
        for k in 0..q.len() {
            let dq = cols[k].x * y.x + cols[k].y * y.y + cols[k].z * y.z;
            let old = q[k];
            q[k] += dq;
            q[k] = if chain.continuous[k] {
                crate::kinematics::chain::wrap_angle(q[k])
            } else {
                q[k].clamp(chain.lower[k], chain.upper[k])
            };
            moved = moved.max((q[k] - old).abs());
        }
        if moved < 1e-12 {
            break;
        }
    }
    pointing_error(chain, base, target, q)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::chain::tests::kb_pr2;

    fn head() -> Chain {
        Chain::new(&kb_pr2(), "torso_lift_link", "wide_stereo_optical_frame").unwrap()
    }

    #[test]
    fn points_at_targets_around_the_robot() {
        let c = head();
        let base = Pose::from_xyz_rpy([-1.0, 0.0, 1.0], [0.0, 0.0, 1.57]);
        let mut hits = 0;
        for t in [
            DVec3::new(-1.0, 1.0, 0.8),
            DVec3::new(-1.5, 0.6, 0.3),
            DVec3::new(0.0, 0.3, 1.5),
            DVec3::new(-2.0, 0.0, 0.9),
            DVec3::new(-1.0, 3.0, 2.0),
        ] {
            let q = point_at(&c, &base, t, &[0.0, 0.0]).expect("pointable");
            assert!(c.within_limits(&q, 0.0));
            assert!(pointing_error(&c, &base, t, &q) <= POINT_TOL);
            // The axis passes within a millimetre per metre of the target.
            let tip = c.tip_pose(&base, &q);
            let z = tip.q * DVec3::Z;
            let d = t - tip.t;
            assert!(d.dot(z) > 0.0);
            assert!((d - z * d.dot(z)).length() <= POINT_TOL * d.length() + 1e-9);
            hits += 1;
        }
        assert_eq!(hits, 5);
    }

    /// Seeded targets in front of and beside the PR2 (1–3 m from its base,
    /// within ±120° of straight ahead, 0–1.4 m above the floor): all are in
    /// the head's range, and all are pointed at from the zero pose.
    #[test]
    fn points_at_every_target_in_range() {
        let def = kb_pr2();
        let c = Chain::new(&def, "torso_lift_link", "wide_stereo_optical_frame").unwrap();
        // The PR2 at the origin, torso down, facing +x.
        let model = crate::world::objects::Model::new(
            envision_interpreter::Atom::new("pr2"),
            def,
            Pose::IDENTITY,
        );
        let base = c.base_pose(&model);
        let mut rng = envision_interpreter::library::system::Rng::seeded(12);
        for _ in 0..300 {
            let r = 1.0 + 2.0 * rng.float();
            let a = (2.0 * rng.float() - 1.0) * 2.1;
            let t = DVec3::new(r * a.cos(), r * a.sin(), 1.4 * rng.float());
            let q = point_at(&c, &base, t, &[0.0, 0.0]).unwrap_or_else(|| panic!("{t:?}"));
            assert!(pointing_error(&c, &base, t, &q) <= POINT_TOL);
            assert!(c.within_limits(&q, 0.0));
        }
    }

    #[test]
    fn behind_the_pan_range_is_none() {
        let c = head();
        let base = Pose::IDENTITY;
        // The pan joint stops short of +-pi: straight behind cannot be seen.
        assert!(c.upper[0] < std::f64::consts::PI - 0.1);
        assert!(point_at(&c, &base, DVec3::new(-2.0, 0.0, 0.3), &[0.0, 0.0]).is_none());
        // Beside it can.
        assert!(point_at(&c, &base, DVec3::new(0.0, 2.0, 0.3), &[0.0, 0.0]).is_some());
    }
}
