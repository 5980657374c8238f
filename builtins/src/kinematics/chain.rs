//! Kinematic chains: the joints between a base link and a tip link of a
//! URDF model, with every fixed joint folded into a constant transform.
//!
//! Inverse kinematics evaluates forward kinematics hundreds of times per
//! solve, so a chain keeps only what moves: one segment per movable joint
//! (the constant transform from the previous segment's frame to this joint's
//! frame, the axis, revolute or prismatic) and one constant transform after
//! the last joint (the fixed joints to the tip plus an optional tool
//! offset). The PR2's gripper tool frame hangs off `?_wrist_roll_link` by a
//! fixed joint, so a chain to `r_gripper_tool_frame` is the same 7 joints as
//! one to `r_wrist_roll_link` with a longer constant tail.
//!
//! Mimic joints on the path: when the joint they follow is one of the
//! chain's own joints they move with it (value = multiplier · source +
//! offset, and the Jacobian column of the source gains their contribution);
//! when it is not, they are folded as fixed: at the value they take for a
//! given joint vector with [`Chain::new_at`] (a model's current values),
//! at their value with the source at 0 with [`Chain::new`] (a chain holds
//! no model state). No PR2 arm or head chain has a mimic joint on its
//! path.

use crate::pose::Pose;
use crate::world::objects::Model;
use crate::world::urdf::{JointKind, ModelDef};
use envision_interpreter::Atom;
use rapier3d::glamx::{DMat3, DQuat, DVec3};
use std::f64::consts::PI;
use std::sync::Arc;

/// Why a chain cannot be built.
#[derive(Debug, Clone)]
pub enum ChainError {
    /// No link of that name in the model.
    UnknownLink(String),
    /// The base is not on the tip's path to the root.
    NotAnAncestor {
        /// The base link asked for.
        base: String,
        /// The tip link asked for.
        tip: String,
    },
}

impl std::fmt::Display for ChainError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            ChainError::UnknownLink(l) => write!(f, "no link {l} in the model"),
            ChainError::NotAnAncestor { base, tip } => {
                write!(f, "{base} is not an ancestor of {tip}")
            }
        }
    }
}

/// One movable joint of a chain.
#[derive(Clone, Debug)]
pub(crate) struct Segment {
    /// The joint frame in the previous segment's moved frame (or the base
    /// link's frame for the first): fixed joints folded in, then the joint's
    /// own origin.
    pub(crate) pre: Pose,
    /// Unit axis in the joint frame.
    pub(crate) axis: DVec3,
    /// Translation along the axis rather than rotation about it.
    pub(crate) prismatic: bool,
    /// Which chain variable drives it.
    pub(crate) var: usize,
    /// Value = `mult * q[var] + offset` (1 and 0 unless a mimic joint).
    pub(crate) mult: f64,
    /// See `mult`.
    pub(crate) offset: f64,
    /// `pre` re-expressed for the fast path: each joint frame is turned so
    /// that its axis is z (`A` with `A z = axis`), so this is
    /// `A_prevᵀ · pre · A` as a rotation matrix and ...
    pub(crate) rpre: DMat3,
    /// ... `A_prevᵀ · pre.t`.
    pub(crate) tpre: DVec3,
}

impl Segment {
    /// The joint's value for the chain's values `q` (a missing value, from
    /// a `q` shorter than the chain, counts as 0: never a panic).
    #[inline]
    pub(crate) fn value(&self, q: &[f64]) -> f64 {
        self.mult * q.get(self.var).copied().unwrap_or(0.0) + self.offset
    }

    /// Move the frame `(t, r)` through this segment at values `q`: the
    /// constant transform, then the joint's motion about (along) the
    /// frame's z; the joint's world origin and axis. The hot loop of IK: a
    /// rotation about z changes two columns of the matrix (12 products),
    /// far cheaper than a general quaternion or matrix product, and the
    /// axis is the z column for free.
    #[inline]
    pub(crate) fn advance(&self, t: &mut DVec3, r: &mut DMat3, q: &[f64]) -> (DVec3, DVec3) {
        *t += *r * self.tpre;
        *r *= self.rpre;
        let axis = r.z_axis;
        let origin = *t;
        let v = self.value(q);
        if self.prismatic {
            *t += axis * v;
        } else {
            let (sn, cs) = v.sin_cos();
            let (x, y) = (r.x_axis, r.y_axis);
            r.x_axis = x * cs + y * sn;
            r.y_axis = y * cs - x * sn;
        }
        (origin, axis)
    }

    #[inline]
    pub(crate) fn motion(&self, v: f64) -> Pose {
        if self.prismatic {
            Pose {
                t: self.axis * v,
                q: DQuat::IDENTITY,
            }
        } else {
            Pose {
                t: DVec3::ZERO,
                q: DQuat::from_axis_angle(self.axis, v),
            }
        }
    }
}

/// The movable joints from a base link to a tip link.
#[derive(Clone, Debug)]
pub struct Chain {
    /// Link index of the base in the `ModelDef`.
    pub base_link: usize,
    /// Link index of the tip.
    pub tip_link: usize,
    /// An extra fixed frame after the tip link (identity unless set with
    /// [`Chain::with_tip_offset`]).
    pub tip_offset: Pose,
    /// The chain's variables: movable, non-mimic joint indices
    /// (`def.joints`), base to tip.
    pub joints: Vec<usize>,
    /// Lower limit per variable (`-inf` when unlimited).
    pub lower: Vec<f64>,
    /// Upper limit per variable (`inf` when unlimited).
    pub upper: Vec<f64>,
    /// Per variable: an unlimited rotation (continuous, or revolute without
    /// limits), whose values are wrapped into (-pi, pi].
    pub continuous: Vec<bool>,
    pub(crate) segs: Vec<Segment>,
    /// Fixed transform from the last segment's moved frame to the tip link.
    post: Pose,
    /// `post` then `tip_offset`.
    pub(crate) tail: Pose,
    /// `tail` in the last segment's z-aligned frame (rotation) ...
    tail_r: DMat3,
    /// ... and translation.
    tail_t: DVec3,
    /// A digest of everything the chain's kinematics depend on (segments,
    /// limits, tail), so that a cache of IK answers can tell chains apart
    /// without holding them.
    pub(crate) digest: u64,
}

/// How many chains a thread keeps for [`Chain::shared`].
pub const SHARED_CHAINS: usize = 16;

/// One cached chain: the definition it was built from, its base and tip
/// links, and the chain.
type SharedChain = (Arc<ModelDef>, String, String, Chain);

thread_local! {
    /// [`Chain::shared`]'s cache.
    static SHARED: std::cell::RefCell<Vec<SharedChain>> =
        const { std::cell::RefCell::new(Vec::new()) };
}

/// The rotation taking z onto `axis`.
fn align(axis: DVec3) -> DMat3 {
    if axis.length_squared() < 0.5 {
        return DMat3::IDENTITY;
    }
    DMat3::from_quat(DQuat::from_rotation_arc(DVec3::Z, axis))
}

/// Wrap an angle into (-pi, pi].
pub fn wrap_angle(a: f64) -> f64 {
    if a > -PI && a <= PI {
        return a;
    }
    let r = a.rem_euclid(2.0 * PI); // [0, 2pi)
    if r > PI {
        r - 2.0 * PI
    } else {
        r
    }
}

impl Chain {
    /// The chain of `def` from link `base` to link `tip` (names). Mimic
    /// joints whose master is outside the chain are fixed at their value
    /// with the master at 0 (see [`Chain::new_at`]).
    pub fn new(def: &ModelDef, base: &str, tip: &str) -> Result<Chain, ChainError> {
        Chain::new_at(def, base, tip, &[])
    }

    /// [`Chain::new`] for a loaded model, from the thread's cache of the
    /// last [`SHARED_CHAINS`] chains built: the reaching and seeing natives
    /// build the arms' and the head's chains for every question, and a
    /// chain depends only on the model's (immutable, shared) definition and
    /// the two links. The cache keeps the definitions alive, so an address
    /// it compares is never reused while it is kept.
    pub fn shared(def: &Arc<ModelDef>, base: &str, tip: &str) -> Result<Chain, ChainError> {
        let hit = SHARED.with_borrow(|c| {
            c.iter()
                .find(|(d, b, t, _)| Arc::ptr_eq(d, def) && b == base && t == tip)
                .map(|e| e.3.clone())
        });
        if let Some(c) = hit {
            return Ok(c);
        }
        let c = Chain::new(def, base, tip)?;
        SHARED.with_borrow_mut(|cache| {
            if cache.len() >= SHARED_CHAINS {
                cache.remove(0);
            }
            cache.push((def.clone(), base.to_string(), tip.to_string(), c.clone()));
        });
        Ok(c)
    }

    /// [`Chain::new`], with the mimic joints whose master is outside the
    /// chain fixed at the values they take for `joints` (a model's joint
    /// vector, e.g. `model.joints`; a master it lacks counts as 0).
    pub fn new_at(
        def: &ModelDef,
        base: &str,
        tip: &str,
        joints_now: &[f64],
    ) -> Result<Chain, ChainError> {
        let link = |n: &str| {
            def.link_index
                .get(&Atom::new(n))
                .copied()
                .ok_or_else(|| ChainError::UnknownLink(n.to_string()))
        };
        let base_link = link(base)?;
        let tip_link = link(tip)?;
        // The joint whose child is each link.
        let mut parent_joint = vec![usize::MAX; def.links.len()];
        for (j, jd) in def.joints.iter().enumerate() {
            if jd.child < parent_joint.len() {
                parent_joint[jd.child] = j;
            }
        }
        // Walk up from the tip; the walk is bounded by the link count, so a
        // malformed (cyclic) tree cannot loop.
        let mut path = Vec::new();
        let mut l = tip_link;
        while l != base_link {
            let j = parent_joint[l];
            if j == usize::MAX || path.len() > def.links.len() {
                return Err(ChainError::NotAnAncestor {
                    base: base.to_string(),
                    tip: tip.to_string(),
                });
            }
            path.push(j);
            l = def.joints[j].parent;
        }
        path.reverse();

        let mut joints = Vec::new();
        let mut lower = Vec::new();
        let mut upper = Vec::new();
        let mut continuous = Vec::new();
        for &j in &path {
            let jd = &def.joints[j];
            if jd.movable() {
                joints.push(j);
                let rot = matches!(jd.kind, JointKind::Revolute | JointKind::Continuous);
                if jd.limited() {
                    lower.push(jd.lower);
                    upper.push(jd.upper);
                    continuous.push(false);
                } else {
                    lower.push(f64::NEG_INFINITY);
                    upper.push(f64::INFINITY);
                    continuous.push(rot);
                }
            }
        }
        let mut segs = Vec::new();
        let mut cur = Pose::IDENTITY;
        for &j in &path {
            let jd = &def.joints[j];
            let prismatic = jd.kind == JointKind::Prismatic;
            let drive = match (jd.kind, jd.mimic) {
                (JointKind::Fixed, _) => None,
                // A zero axis moves nothing: fixed. (The URDF loader makes a
                // zero axis x; this guards hand-built definitions.)
                _ if jd.axis.length_squared() < 1e-12 => None,
                (_, None) => joints.iter().position(|&x| x == j).map(|v| (v, 1.0, 0.0)),
                (_, Some((src, mult, off))) => match joints.iter().position(|&x| x == src) {
                    Some(v) => Some((v, mult, off)),
                    None => {
                        // Folded as fixed at its value for `joints_now`.
                        let v = joints_now.get(src).copied().unwrap_or(0.0) * mult + off;
                        let s = Segment {
                            pre: Pose::IDENTITY,
                            axis: jd.axis.normalize(),
                            prismatic,
                            var: 0,
                            mult: 0.0,
                            offset: off,
                            rpre: DMat3::IDENTITY,
                            tpre: DVec3::ZERO,
                        };
                        cur = cur.compose(&jd.origin).compose(&s.motion(v));
                        continue;
                    }
                },
            };
            match drive {
                None => cur = cur.compose(&jd.origin),
                Some((var, mult, offset)) => {
                    segs.push(Segment {
                        pre: cur.compose(&jd.origin),
                        axis: jd.axis.normalize_or_zero(),
                        prismatic,
                        var,
                        mult,
                        offset,
                        rpre: DMat3::IDENTITY,
                        tpre: DVec3::ZERO,
                    });
                    cur = Pose::IDENTITY;
                }
            }
        }
        let mut prev = DMat3::IDENTITY;
        for sg in segs.iter_mut() {
            let a = align(sg.axis);
            sg.rpre = prev.transpose() * DMat3::from_quat(sg.pre.q) * a;
            sg.tpre = prev.transpose() * sg.pre.t;
            prev = a;
        }
        let mut c = Chain {
            base_link,
            tip_link,
            tip_offset: Pose::IDENTITY,
            joints,
            lower,
            upper,
            continuous,
            segs,
            post: cur,
            tail: cur,
            tail_r: DMat3::IDENTITY,
            tail_t: DVec3::ZERO,
            digest: 0,
        };
        c.set_tail(cur);
        Ok(c)
    }

    /// Set the constant frame after the last joint (and the digest, which
    /// covers it).
    fn set_tail(&mut self, tail: Pose) {
        let a = self.segs.last().map_or(DMat3::IDENTITY, |s| align(s.axis));
        self.tail = tail;
        self.tail_r = a.transpose() * DMat3::from_quat(tail.q);
        self.tail_t = a.transpose() * tail.t;
        self.digest = self.digest_of();
    }

    /// FNV-1a over the bits of every number the kinematics use.
    fn digest_of(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        let mut eat = |x: u64| {
            h = (h ^ x).wrapping_mul(0x0100_0000_01b3);
        };
        let pose = |p: &Pose| [p.t.x, p.t.y, p.t.z, p.q.x, p.q.y, p.q.z, p.q.w];
        for sg in &self.segs {
            for x in pose(&sg.pre) {
                eat(x.to_bits());
            }
            for x in [sg.axis.x, sg.axis.y, sg.axis.z, sg.mult, sg.offset] {
                eat(x.to_bits());
            }
            eat(sg.prismatic as u64);
            eat(sg.var as u64);
        }
        for k in 0..self.joints.len() {
            eat(self.lower[k].to_bits());
            eat(self.upper[k].to_bits());
            eat(self.continuous[k] as u64);
        }
        for x in pose(&self.tail) {
            eat(x.to_bits());
        }
        h
    }

    /// The tip pose from the last segment's moved frame.
    #[inline]
    fn tip_from(&self, t: DVec3, r: DMat3) -> Pose {
        let m = r * self.tail_r;
        Pose::new(t + r * self.tail_t, DQuat::from_mat3(&m))
    }

    /// The same chain with a fixed frame `p` (in the tip link's frame)
    /// added after the tip.
    pub fn with_tip_offset(mut self, p: Pose) -> Chain {
        self.tip_offset = p;
        self.set_tail(self.post.compose(&p));
        self
    }

    /// A digest of everything the chain's kinematics depend on.
    pub fn digest(&self) -> u64 {
        self.digest
    }

    /// Number of variables.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The current values of the chain's joints in `model`.
    pub fn read(&self, model: &Model) -> Vec<f64> {
        self.joints
            .iter()
            .map(|&j| model.joints.get(j).copied().unwrap_or(0.0))
            .collect()
    }

    /// Set the chain's joints of `model` to `q` and recompute its links.
    pub fn write(&self, model: &mut Model, q: &[f64]) {
        for (&j, &v) in self.joints.iter().zip(q) {
            if let Some(x) = model.joints.get_mut(j) {
                *x = v;
            }
        }
        model.update_joints(&self.joints);
    }

    /// The world pose of the base link in `model` now.
    pub fn base_pose(&self, model: &Model) -> Pose {
        model
            .links
            .get(self.base_link)
            .copied()
            .unwrap_or(model.base)
    }

    /// Forward kinematics: the world pose of the tip (with its offset) for
    /// the base link at `base_world` and chain values `q` (missing values
    /// count as 0, extra ones are ignored).
    pub fn tip_pose(&self, base_world: &Pose, q: &[f64]) -> Pose {
        let (mut t, mut r) = (base_world.t, DMat3::from_quat(base_world.q));
        for s in &self.segs {
            s.advance(&mut t, &mut r, q);
        }
        self.tip_from(t, r)
    }

    /// Clamp `q` into the limits and wrap the unlimited rotations.
    pub fn normalize(&self, q: &mut [f64]) {
        for (k, v) in q.iter_mut().enumerate() {
            if self.continuous[k] {
                *v = wrap_angle(*v);
            } else {
                *v = v.clamp(self.lower[k], self.upper[k]);
            }
        }
    }

    /// Are all values within the limits (with a tolerance `eps`)?
    pub fn within_limits(&self, q: &[f64], eps: f64) -> bool {
        q.iter()
            .enumerate()
            .all(|(k, &v)| v.is_finite() && v >= self.lower[k] - eps && v <= self.upper[k] + eps)
    }

    /// The point the chain's reach is measured from (in the base link's
    /// frame) and a bound on the distance of the tip from it: the origin
    /// of the first joint when it is a rotation (it does not move), the
    /// base link's origin otherwise; the sum of the lengths of the constant
    /// offsets after it, plus the travel of prismatic joints. `inf` when a
    /// prismatic joint is unlimited.
    pub fn reach(&self) -> (DVec3, f64) {
        let (centre, r) = self.reach_of(self.segs.len());
        let last_travel = match self.segs.last() {
            Some(s) if s.prismatic => {
                let lo = self.lower[s.var] * s.mult + s.offset;
                let hi = self.upper[s.var] * s.mult + s.offset;
                lo.abs().max(hi.abs())
            }
            _ => 0.0,
        };
        (centre, r + last_travel + self.tail.t.length())
    }

    /// Can the tip reach the pose `target` within `pos_slack` and
    /// `rot_slack` at all? [`Chain::within_reach`] of its position, and,
    /// when the last joint is a rotation, the same for that joint's origin:
    /// a full pose fixes it (the tip's constant offset from it, turned by
    /// the target's orientation, whatever the joint's angle), and it must
    /// lie within the reach of the joints before it. For the PR2 arm that
    /// is the wrist: a gripper pose whose wrist would be beyond the
    /// shoulder's 0.82 m is refused without iterating. Necessary only.
    pub fn pose_within_reach(
        &self,
        base_world: &Pose,
        target: &Pose,
        pos_slack: f64,
        rot_slack: f64,
    ) -> bool {
        if !self.within_reach(base_world, target.t, pos_slack) {
            return false;
        }
        let Some(last) = self.segs.last() else {
            return true;
        };
        if last.prismatic {
            return true;
        }
        let (centre, r) = self.reach_of(self.segs.len());
        // tip = O · Rz(v) · tail, so O's origin = tip.t - tip.R · R_tailᵀ t_tail.
        let off = self.tail.q.conjugate() * self.tail.t;
        let o = target.t - target.q * off;
        let slack = pos_slack + rot_slack * off.length();
        base_world.apply(centre).distance(o) <= r + slack
    }

    /// [`Chain::reach`] of the origin of segment `m - 1`'s joint (`m` =
    /// number of segments: the last joint), without the tail.
    fn reach_of(&self, m: usize) -> (DVec3, f64) {
        let mut r = 0.0;
        let mut centre = DVec3::ZERO;
        for (i, s) in self.segs.iter().take(m).enumerate() {
            if i == 0 && !s.prismatic {
                centre = s.pre.t;
            } else {
                r += s.pre.t.length();
            }
            // The last joint's own travel does not move its origin.
            if s.prismatic && i + 1 < m {
                let lo = self.lower[s.var] * s.mult + s.offset;
                let hi = self.upper[s.var] * s.mult + s.offset;
                r += lo.abs().max(hi.abs());
            }
        }
        (centre, r)
    }

    /// Can the tip get within `slack` of the world point `p` at all, by
    /// [`Chain::reach`]? A necessary condition only (limits are not
    /// considered); what `ik::solve` checks before iterating.
    pub fn within_reach(&self, base_world: &Pose, p: DVec3, slack: f64) -> bool {
        let (centre, r) = self.reach();
        base_world.apply(centre).distance(p) <= r + slack
    }

    /// World origins and axes of every segment's joint and the tip pose
    /// (for Jacobians), written into `frames` (one per segment).
    pub(crate) fn frames(
        &self,
        base_world: &Pose,
        q: &[f64],
        frames: &mut [(DVec3, DVec3)],
    ) -> Pose {
        let (mut t, mut r) = (base_world.t, DMat3::from_quat(base_world.q));
        for (s, f) in self.segs.iter().zip(frames.iter_mut()) {
            *f = s.advance(&mut t, &mut r, q);
        }
        self.tip_from(t, r)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::world::urdf;
    use std::path::PathBuf;
    use std::sync::Arc;

    /// The project's own PR2 (no meshes needed).
    pub(crate) fn kb_pr2() -> Arc<ModelDef> {
        let f = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../kb/models/pr2.urdf");
        let mut w = Vec::new();
        Arc::new(urdf::load(&f, &[], &mut w).expect("kb pr2 loads"))
    }

    #[test]
    fn shared_chains_are_the_chains_new_builds() {
        let def = kb_pr2();
        let other = kb_pr2();
        for _ in 0..3 {
            for (b, t) in [
                ("torso_lift_link", "r_gripper_tool_frame"),
                ("torso_lift_link", "wide_stereo_optical_frame"),
            ] {
                let fresh = Chain::new(&def, b, t).unwrap();
                for d in [&def, &other] {
                    let c = Chain::shared(d, b, t).unwrap();
                    assert_eq!(c.digest(), fresh.digest());
                    assert_eq!(c.joints, fresh.joints);
                }
            }
        }
        assert!(Chain::shared(&def, "torso_lift_link", "no_such_link").is_err());
        assert!(SHARED.with_borrow(|c| c.len()) <= SHARED_CHAINS);
    }

    fn lcg(s: &mut u64) -> f64 {
        *s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*s >> 11) as f64 / (1u64 << 53) as f64
    }

    fn close(a: &Pose, b: &Pose) -> bool {
        a.distance(b) < 1e-9 && a.angle_to(b) < 1e-7
    }

    #[test]
    fn chain_fk_equals_model_fk() {
        let def = kb_pr2();
        let base = Pose::from_xyz_rpy([-1.0, 0.2, 0.0], [0.0, 0.0, 1.3]);
        let mut s = 7u64;
        for (b, t) in [
            ("torso_lift_link", "r_gripper_tool_frame"),
            ("torso_lift_link", "l_gripper_tool_frame"),
            ("torso_lift_link", "r_wrist_roll_link"),
            ("torso_lift_link", "wide_stereo_optical_frame"),
            ("base_footprint", "r_gripper_tool_frame"),
        ] {
            let c = Chain::new(&def, b, t).unwrap();
            let mut model = Model::new(Atom::new("pr2"), def.clone(), base);
            for _ in 0..50 {
                let q: Vec<f64> = (0..c.dof())
                    .map(|k| {
                        let (lo, hi) = (c.lower[k].max(-3.0), c.upper[k].min(3.0));
                        lo + (hi - lo) * lcg(&mut s)
                    })
                    .collect();
                c.write(&mut model, &q);
                assert_eq!(c.read(&model), q);
                let full = def.forward_kinematics(&model.base, &model.joints);
                let got = c.tip_pose(&c.base_pose(&model), &q);
                assert!(close(&got, &full[c.tip_link]), "{b} -> {t}");
            }
        }
    }

    #[test]
    fn pr2_chains_have_the_expected_joints() {
        let def = kb_pr2();
        let names = |c: &Chain| -> Vec<&str> {
            c.joints
                .iter()
                .map(|&j| def.joints[j].name.name())
                .collect()
        };
        let arm = Chain::new(&def, "torso_lift_link", "r_gripper_tool_frame").unwrap();
        assert_eq!(
            names(&arm),
            [
                "r_shoulder_pan_joint",
                "r_shoulder_lift_joint",
                "r_upper_arm_roll_joint",
                "r_elbow_flex_joint",
                "r_forearm_roll_joint",
                "r_wrist_flex_joint",
                "r_wrist_roll_joint"
            ]
        );
        assert_eq!(
            arm.continuous,
            [false, false, false, false, true, false, true]
        );
        assert!(arm.lower[4].is_infinite() && arm.upper[6].is_infinite());
        let head = Chain::new(&def, "torso_lift_link", "wide_stereo_optical_frame").unwrap();
        assert_eq!(names(&head), ["head_pan_joint", "head_tilt_joint"]);
        let (_, reach) = arm.reach();
        assert!(reach > 0.8 && reach < 1.5, "{reach}");
    }

    /// Every configuration's tip lies within the reach bound, and the bound
    /// is not loose by more than a few centimetres for the PR2 arm.
    #[test]
    fn reach_bounds_every_tip_and_is_tight() {
        let def = kb_pr2();
        let c = Chain::new(&def, "torso_lift_link", "r_gripper_tool_frame").unwrap();
        let base = Pose::from_xyz_rpy([0.3, -0.2, 1.0], [0.0, 0.0, 0.7]);
        let (centre, r) = c.reach();
        let mut s = 3u64;
        let mut far: f64 = 0.0;
        for _ in 0..2000 {
            let q: Vec<f64> = (0..c.dof())
                .map(|k| {
                    let (lo, hi) = (c.lower[k].max(-3.0), c.upper[k].min(3.0));
                    lo + (hi - lo) * lcg(&mut s)
                })
                .collect();
            let tip_pose = c.tip_pose(&base, &q);
            let tip = tip_pose.t;
            assert!(c.within_reach(&base, tip, 0.0));
            assert!(c.pose_within_reach(&base, &tip_pose, 1e-9, 0.0));
            far = far.max(base.apply(centre).distance(tip));
        }
        // Stretched out (all zero) is the farthest.
        let straight = base.apply(centre).distance(c.tip_pose(&base, &[0.0; 7]).t);
        assert!(
            r - straight < 0.05 && far <= straight + 1e-9,
            "{r} {straight} {far}"
        );
        assert!(!c.within_reach(&base, base.t + DVec3::new(3.0, 0.0, 0.0), 0.01));
        // Stretched straight out with the gripper turned back: the tip is
        // within reach, the wrist (0.18 m behind the tool frame) is not.
        let s0 = c.tip_pose(&base, &[0.0; 7]);
        let back = Pose::new(s0.t, s0.q * DQuat::from_rotation_z(PI));
        assert!(c.within_reach(&base, back.t, 0.0));
        assert!(!c.pose_within_reach(&base, &back, 0.01, 0.1));
        assert!(c.pose_within_reach(&base, &s0, 0.0, 0.0));
    }

    #[test]
    fn tip_offset_is_applied_in_the_tip_frame() {
        let def = kb_pr2();
        let off = Pose::from_xyz(0.1, 0.0, 0.0);
        let a = Chain::new(&def, "torso_lift_link", "r_gripper_tool_frame").unwrap();
        let b = a.clone().with_tip_offset(off);
        let q = [0.1, 0.2, -0.3, -0.5, 1.0, -0.4, 2.0];
        let pa = a.tip_pose(&Pose::IDENTITY, &q);
        let pb = b.tip_pose(&Pose::IDENTITY, &q);
        assert!(close(&pa.compose(&off), &pb));
        // A short q counts the missing values as 0.
        let short = a.tip_pose(&Pose::IDENTITY, &q[..3]);
        let padded = a.tip_pose(&Pose::IDENTITY, &[q[0], q[1], q[2], 0.0, 0.0, 0.0, 0.0]);
        assert!(close(&short, &padded));
    }

    #[test]
    fn bad_chains_are_errors() {
        let def = kb_pr2();
        assert!(matches!(
            Chain::new(&def, "torso_lift_link", "no_such_link"),
            Err(ChainError::UnknownLink(l)) if l == "no_such_link"
        ));
        assert!(matches!(
            Chain::new(&def, "r_gripper_tool_frame", "torso_lift_link"),
            Err(ChainError::NotAnAncestor { .. })
        ));
        assert!(matches!(
            Chain::new(&def, "l_shoulder_pan_link", "r_gripper_tool_frame"),
            Err(ChainError::NotAnAncestor { .. })
        ));
        // A link to itself is a chain without joints.
        let c = Chain::new(&def, "torso_lift_link", "torso_lift_link").unwrap();
        assert_eq!(c.dof(), 0);
    }

    /// A small arm written here: a continuous base joint about z, a
    /// revolute joint whose axis is written unnormalised, a prismatic
    /// joint, a joint written with a zero axis (the loader makes it x, as
    /// URDF's default), a fixed tool frame.
    const SMALL: &str = r#"<robot name="small">
  <link name="base"/><link name="turn"/><link name="arm"/><link name="slider"/>
  <link name="dead"/><link name="tool"/>
  <joint name="j_turn" type="continuous"><parent link="base"/><child link="turn"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/></joint>
  <joint name="j_arm" type="revolute"><parent link="turn"/><child link="arm"/>
    <origin xyz="0 0 0.2"/><axis xyz="0 3 0"/>
    <limit lower="-1.5" upper="1.5" effort="1" velocity="1"/></joint>
  <joint name="j_slide" type="prismatic"><parent link="arm"/><child link="slider"/>
    <origin xyz="0.3 0 0"/><axis xyz="1 0 0"/>
    <limit lower="0" upper="0.25" effort="1" velocity="1"/></joint>
  <joint name="j_dead" type="revolute"><parent link="slider"/><child link="dead"/>
    <axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="j_tool" type="fixed"><parent link="dead"/><child link="tool"/>
    <origin xyz="0.05 0 0" rpy="0 0.3 0"/></joint>
</robot>"#;

    #[test]
    fn any_urdf_chain_matches_fk_and_solves() {
        let dir = std::env::temp_dir().join(format!("envision_kin_{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("small.urdf");
        std::fs::write(&f, SMALL).unwrap();
        let def = Arc::new(urdf::load(&f, &[], &mut Vec::new()).expect("loads"));
        let c = Chain::new(&def, "base", "tool").unwrap();
        assert_eq!(c.dof(), 4);
        assert_eq!(c.continuous, [true, false, false, false]);
        assert_eq!(c.segs.len(), 4);
        assert!((c.segs[1].axis - DVec3::Y).length() < 1e-12);
        assert!((c.segs[3].axis - DVec3::X).length() < 1e-12);
        let (_, r) = c.reach();
        assert!((r - (0.2 + 0.3 + 0.25 + 0.05)).abs() < 1e-12, "{r}");
        let base = Pose::from_xyz_rpy([1.0, 2.0, 0.0], [0.0, 0.0, 0.5]);
        let mut model = Model::new(Atom::new("small"), def.clone(), base);
        let mut s = 5u64;
        for _ in 0..50 {
            let q = [
                -3.0 + 6.0 * lcg(&mut s),
                -1.5 + 3.0 * lcg(&mut s),
                0.25 * lcg(&mut s),
                -1.0 + 2.0 * lcg(&mut s),
            ];
            c.write(&mut model, &q);
            let got = c.tip_pose(&c.base_pose(&model), &q);
            assert!(close(&got, &model.links[c.tip_link]));
        }
        // Position IK of a point it reaches.
        let mut rng = envision_interpreter::library::system::Rng::seeded(8);
        let goal = c.tip_pose(&base, &[2.5, 0.7, 0.1, 0.4]);
        let opts = crate::kinematics::ik::IkOptions {
            mode: crate::kinematics::ik::IkMode::Position,
            ..Default::default()
        };
        let sol = crate::kinematics::ik::solve(&c, &base, &goal, &[0.0; 4], &opts, &mut rng)
            .expect("reachable");
        assert!(c.tip_pose(&base, &sol.q).t.distance(goal.t) <= 1e-4);
        assert!(sol.q[0] > -PI && sol.q[0] <= PI);
        assert!((0.0..=0.25).contains(&sol.q[2]));
    }

    #[test]
    fn angles_wrap_into_half_open_interval() {
        assert_eq!(wrap_angle(PI), PI);
        assert!((wrap_angle(-PI) - PI).abs() < 1e-12);
        assert!((wrap_angle(3.0 * PI + 0.1) - (-PI + 0.1)).abs() < 1e-12);
        assert!((wrap_angle(-7.0) - (-7.0 + 2.0 * PI)).abs() < 1e-12);
    }

    /// A mimic joint whose source is in the chain moves with it; one whose
    /// source is outside is folded at its value with the source at 0.
    #[test]
    fn mimic_joints_follow_their_source_or_fold() {
        let def = kb_pr2();
        // In the kb PR2 (as in the real one) the finger tip joint mimics
        // the finger joint.
        let c = Chain::new(&def, "r_gripper_palm_link", "r_gripper_l_finger_tip_link").unwrap();
        assert_eq!(c.dof(), 1);
        assert_eq!(c.segs.len(), 2);
        let mut model = Model::new(Atom::new("pr2"), def.clone(), Pose::IDENTITY);
        c.write(&mut model, &[0.4]);
        let full = def.forward_kinematics(&model.base, &model.joints);
        let got = c.tip_pose(&c.base_pose(&model), &[0.4]);
        assert!(close(&got, &full[c.tip_link]));
        let at_zero = c.tip_pose(&c.base_pose(&model), &[0.0]);
        assert!(!close(&got, &at_zero));
        // Source outside the chain: no variable, the tip joint at 0.
        let f = Chain::new(
            &def,
            "r_gripper_l_finger_link",
            "r_gripper_l_finger_tip_link",
        )
        .unwrap();
        assert_eq!(f.dof(), 0);
        c.write(&mut model, &[0.0]);
        let full = def.forward_kinematics(&model.base, &model.joints);
        let got = f.tip_pose(&model.links[f.base_link], &[]);
        assert!(close(&got, &full[f.tip_link]));
        // ... or at the master's current value, given the model's joints.
        c.write(&mut model, &[0.3]);
        let g = Chain::new_at(
            &def,
            "r_gripper_l_finger_link",
            "r_gripper_l_finger_tip_link",
            &model.joints,
        )
        .unwrap();
        let got = g.tip_pose(&model.links[g.base_link], &[]);
        assert!(close(&got, &model.links[g.tip_link]));
        assert!(!close(&got, &f.tip_pose(&model.links[f.base_link], &[])));
    }
}
