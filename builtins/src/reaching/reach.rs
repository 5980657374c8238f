//! Reachability and blocking: inverse kinematics per grasp and arm, and
//! the collisions of the robot in the configurations found.
//!
//! CRAM asks, for each grasp of the object and each arm, whether an IK
//! solution puts the gripper at the grasp pose; `reachable` is that
//! question, with the gripper within 1 cm and 0.1 rad of the grasp pose.
//! The solver's answer is checked here again by forward kinematics (and
//! against the joint limits) rather than trusted. `blocking` takes the
//! configurations found (for each arm and grasp: the grasp and, when it has
//! a solution of its own, the pre-grasp) and collects what the arm's links
//! then penetrate, besides the object and what it stands on.

use crate::geometry;
use crate::kinematics::chain::{Chain, ChainError};
use crate::kinematics::ik::{self, IkMode, IkOptions};
use crate::pose::Pose;
use crate::reaching::grasps::{self, Grasp};
use crate::world::objects::Model;
use crate::world::shapes::{part_box, Bbox, Geometry};
use crate::world::urdf::ModelDef;
use crate::world::{BodyId, Target, World};
use envision_interpreter::library::system::Rng;
use envision_interpreter::Atom;
use rapier3d::parry::query;

/// The contract's position tolerance: the gripper within 1 cm of the grasp.
pub const POS_TOL: f64 = 0.01;
/// The contract's orientation tolerance, radians.
pub const ROT_TOL: f64 = 0.1;

/// An arm: its name (`left`, `right`) and its chain from the arm's base
/// link to the tool frame.
pub struct Arm {
    /// The name a KB gives it (`robot_arm/4`).
    pub name: Atom,
    /// The kinematic chain.
    pub chain: Chain,
}

impl Arm {
    /// The arm `name` of a model: the chain from `base` to `tip`.
    pub fn new(
        def: &std::sync::Arc<ModelDef>,
        name: Atom,
        base: &str,
        tip: &str,
    ) -> Result<Arm, ChainError> {
        Ok(Arm {
            name,
            chain: Chain::shared(def, base, tip)?,
        })
    }
}

/// One reaching configuration: an arm, a grasp, and the chain's joint
/// values at the grasp (and at the pre-grasp when that has a solution).
#[derive(Clone, Debug)]
pub struct Reach {
    /// Index into the arms.
    pub arm: usize,
    /// Index into the grasps.
    pub grasp: usize,
    /// The chain's joints at the grasp.
    pub q: Vec<f64>,
    /// The chain's joints at the pre-grasp, if reachable.
    pub pre_q: Option<Vec<f64>>,
}

/// Does `q` put the chain's tip within the contract's tolerances of
/// `target`, inside the joint limits? Forward kinematics decides, not the
/// solver's own report.
pub fn close_enough(chain: &Chain, base_world: &Pose, target: &Pose, q: &[f64]) -> bool {
    if q.len() != chain.dof() {
        return false;
    }
    for (k, &v) in q.iter().enumerate() {
        if !v.is_finite() {
            return false;
        }
        if !chain.continuous[k] && !(chain.lower[k] - 1e-9..=chain.upper[k] + 1e-9).contains(&v) {
            return false;
        }
    }
    let p = chain.tip_pose(base_world, q);
    p.distance(target) <= POS_TOL && p.angle_to(target) <= ROT_TOL
}

/// The options every reaching query solves with: full pose, the
/// contract's tolerances, the solver's default iterations and restarts.
pub fn ik_options() -> IkOptions {
    IkOptions {
        mode: IkMode::Pose,
        pos_tol: POS_TOL,
        rot_tol: ROT_TOL,
        ..IkOptions::default()
    }
}

/// An IK solution for `target` seeded from `seed` with the reaching
/// options ([`ik_options`]), checked by FK.
pub fn solve_checked(
    chain: &Chain,
    base_world: &Pose,
    target: &Pose,
    seed: &[f64],
    rng: &mut Rng,
) -> Option<Vec<f64>> {
    let s = ik::solve(chain, base_world, target, seed, &ik_options(), rng)?;
    close_enough(chain, base_world, target, &s.q).then_some(s.q)
}

/// The reaching configurations of `arm` for object `obj` with each of
/// `grasps`, from the robot's current base and joints (the IK seed). With
/// `first` it stops at the first grasp that reaches; with `pre` it also
/// solves each pre-grasp (seeded from its grasp's solution).
#[allow(clippy::too_many_arguments)]
pub fn arm_reaches(
    w: &World,
    robot: usize,
    obj: usize,
    arm_index: usize,
    arm: &Arm,
    grasps: &[Grasp],
    pre: bool,
    first: bool,
    rng: &mut Rng,
) -> Vec<Reach> {
    let md = &w.models[robot];
    let base_world = arm.chain.base_pose(md);
    let seed = arm.chain.read(md);
    let frame = grasps::grasp_frame(w, obj, md.base.t);
    let mut out = Vec::new();
    for (gi, g) in grasps.iter().enumerate() {
        let (gp, pp) = grasps::world_grasp(&frame, g);
        let Some(q) = solve_checked(&arm.chain, &base_world, &gp, &seed, rng) else {
            continue;
        };
        let pre_q = if pre {
            solve_checked(&arm.chain, &base_world, &pp, &q, rng)
        } else {
            None
        };
        out.push(Reach {
            arm: arm_index,
            grasp: gi,
            q,
            pre_q,
        });
        if first {
            break;
        }
    }
    out
}

/// Can any of `arms` reach object `obj` with any of `grasps` (the first
/// solution ends the search)?
pub fn reachable(
    w: &World,
    robot: usize,
    obj: usize,
    arms: &[Arm],
    grasps: &[Grasp],
    rng: &mut Rng,
) -> bool {
    arms.iter()
        .enumerate()
        .any(|(k, a)| !arm_reaches(w, robot, obj, k, a, grasps, false, true, rng).is_empty())
}

/// Do two geometries overlap by more than `depth` (a penetration, not a
/// touch)? A pair parry cannot measure the depth of counts when parry says
/// they intersect.
pub fn penetrating(ga: &Geometry, pa: &Pose, gb: &Geometry, pb: &Pose, depth: f64) -> bool {
    for a in &ga.parts {
        let ba = part_box(a, pa);
        let wa = pa.compose(&a.local).to_f32();
        for b in &gb.parts {
            if !ba.intersects(&part_box(b, pb)) {
                continue;
            }
            let wb = pb.compose(&b.local).to_f32();
            match query::contact(&wa, &*a.shape, &wb, &*b.shape, 0.0) {
                Ok(Some(c)) if (c.dist as f64) < -depth => return true,
                Ok(_) => {}
                Err(_) => {
                    if query::intersection_test(&wa, &*a.shape, &wb, &*b.shape)
                        .is_ok_and(|i| i.intersecting)
                    {
                        return true;
                    }
                }
            }
        }
    }
    false
}

/// The bodies `blocking` never reports for object `obj`: the object, what
/// it stands on (CRAM's supported-by: in contact and its box centre below
/// the object's), and the objects attached to the robot (they move with
/// it).
pub fn excluded(w: &World, robot: usize, obj: usize, tol: f64) -> Vec<BodyId> {
    let me = BodyId::Object(obj);
    let mut out = vec![me];
    let name = w.models[robot].name;
    for b in w.bodies() {
        if b == me || w.body_model(b) == Some(robot) {
            continue;
        }
        if let BodyId::Object(i) = b {
            if w.objects[i].attached.is_some_and(|a| a.model == name) {
                out.push(b);
                continue;
            }
        }
        let t = crate::predicates::body_target(b);
        if geometry::bodies_touch(w, me, b, tol) && geometry::above(w, Target::Object(obj), t) {
            out.push(b);
        }
    }
    out
}

/// The links an arm moves: every link below the chain's first joint (the
/// arm's links, the gripper and its fingers, whatever is mounted on them).
pub fn arm_links(def: &ModelDef, chain: &Chain) -> Vec<usize> {
    let mut on = vec![false; def.links.len()];
    if let Some(&j0) = chain.joints.first() {
        on[def.joints[j0].child] = true;
    }
    for &j in &def.order {
        let jd = &def.joints[j];
        if on[jd.parent] {
            on[jd.child] = true;
        }
    }
    (0..def.links.len()).filter(|&l| on[l]).collect()
}

/// What the arm's links ([`arm_links`]) penetrate (by more than `depth`)
/// when `arm` is at `q`: bodies of the world that are not the robot's and
/// not in `except`, in [`World::bodies`] order, each once. Only the arm
/// counts: the question is what the arm runs into on its way to the grasp,
/// not what the rest of the robot already touches where it stands.
pub fn collisions(
    w: &World,
    robot: usize,
    arm: &Arm,
    q: &[f64],
    except: &[BodyId],
    depth: f64,
) -> Vec<BodyId> {
    collisions_with(w, &Obstacles::of(w, robot, except), robot, arm, q, depth)
}

/// The bodies an arm may run into, with their poses and world boxes,
/// gathered once per question: `blocking` asks about every configuration
/// of every arm and grasp in the same world, and computing the world's
/// boxes once instead of once per configuration is most of its time.
pub struct Obstacles<'w> {
    bodies: Vec<(BodyId, &'w Geometry, Pose, Bbox)>,
}

impl<'w> Obstacles<'w> {
    /// The bodies of `w` that are not `robot`'s and not in `except`, in
    /// [`World::bodies`] order.
    pub fn of(w: &'w World, robot: usize, except: &[BodyId]) -> Obstacles<'w> {
        let bodies = w
            .bodies()
            .into_iter()
            .filter(|&b| w.body_model(b) != Some(robot) && !except.contains(&b))
            .filter_map(|b| {
                let g = w.body_geometry(b)?;
                let p = w.body_pose(b);
                Some((b, &**g, p, g.world_box(&p)))
            })
            .collect();
        Obstacles { bodies }
    }
}

/// The arm's links ([`arm_links`]) and every link's world pose with the
/// arm at `q`: only the arm's links are worked out again (the rest of the
/// model's poses are kept), to the bit what writing `q` into a copy of the
/// model and updating it gives.
pub fn arm_poses(md: &Model, arm: &Arm, q: &[f64]) -> (Vec<usize>, Vec<Pose>) {
    let links = arm_links(&md.def, &arm.chain);
    let mut on = vec![false; md.def.links.len()];
    for &l in &links {
        on[l] = true;
    }
    let mut joints = md.joints.clone();
    for (&j, &v) in arm.chain.joints.iter().zip(q) {
        if let Some(x) = joints.get_mut(j) {
            *x = v;
        }
    }
    let mut poses = md.links.clone();
    md.def.forward_kinematics_of(&mut poses, &joints, |l| on[l]);
    (links, poses)
}

/// [`collisions`] against obstacles gathered once.
pub fn collisions_with(
    w: &World,
    obstacles: &Obstacles,
    robot: usize,
    arm: &Arm,
    q: &[f64],
    depth: f64,
) -> Vec<BodyId> {
    let md = &w.models[robot];
    let (links, poses) = arm_poses(md, arm, q);
    let mine: Vec<(&Geometry, Pose, Bbox)> = links
        .into_iter()
        .filter_map(|l| {
            let g = md.def.links[l].geometry.as_ref()?;
            let p = poses[l];
            Some((&**g, p, g.world_box(&p)))
        })
        .collect();
    // The arm's whole box first: most of a kitchen is nowhere near it.
    let reach = mine.iter().fold(Bbox::EMPTY, |b, m| b.merged(&m.2));
    let mut out = Vec::new();
    for &(b, gb, pb, bb) in &obstacles.bodies {
        if !reach.intersects(&bb) {
            continue;
        }
        let hit = mine
            .iter()
            .any(|&(g, pl, lb)| lb.intersects(&bb) && penetrating(g, &pl, gb, &pb, depth));
        if hit {
            out.push(b);
        }
    }
    out
}

/// A `blocking` question: what the arms of `robot` run into in `w` in
/// their reaching configurations for object `obj`, with `grasps`, counting
/// penetrations deeper than `tol`.
#[derive(Clone, Copy)]
pub struct Blocking<'a> {
    /// The world asked about.
    pub w: &'a World,
    /// The robot (a model index).
    pub robot: usize,
    /// The object (an object index).
    pub obj: usize,
    /// The robot's arms.
    pub arms: &'a [Arm],
    /// The object's grasps.
    pub grasps: &'a [Grasp],
    /// Penetration depth below which bodies only touch, metres.
    pub tol: f64,
}

impl Blocking<'_> {
    /// What [`Blocking::blockers`]'s answer depends on, as bits: the robot's base and
    /// the joints that move its arms or what they hang from (not its head),
    /// the arms' chains, the grasps, the tolerance, the object, and every
    /// other body (its pose, its geometry by address, what holds it). Two
    /// questions with equal keys have the same answer when the search draws
    /// its random numbers from a generator seeded by the question (the key
    /// without the addresses, [`BlockingKey::seed`], so that the same question
    /// in another engine or run, where the geometries live elsewhere, draws
    /// the same numbers): that makes `blocking/4` a function of the world, as
    /// `visible/3` is, and lets an engine remember its answers. The
    /// geometries come back too: whoever keeps the key keeps them alive, so
    /// that their addresses are not reused while it is kept.
    pub fn key(&self) -> BlockingKey {
        let (w, robot, obj, arms, grasps, tol) = (
            self.w,
            self.robot,
            self.obj,
            self.arms,
            self.grasps,
            self.tol,
        );
        let md = &w.models[robot];
        let def = &md.def;
        let pose = |p: &Pose| [p.t.x, p.t.y, p.t.z, p.q.x, p.q.y, p.q.z, p.q.w].map(f64::to_bits);
        let mut k: Vec<u64> = Vec::with_capacity(256);
        let mut held = Vec::new();
        let mut addresses = Vec::new();
        k.push(robot as u64);
        k.push(obj as u64);
        k.push(tol.to_bits());
        k.extend(pose(&md.base));
        // The links whose poses the arms' questions read: each arm's links,
        // and every ancestor of its chain's base (the torso under the arm).
        let mut parent_joint = vec![usize::MAX; def.links.len()];
        for (j, jd) in def.joints.iter().enumerate() {
            parent_joint[jd.child] = j;
        }
        let mut relevant = vec![false; def.joints.len()];
        for a in arms {
            k.push(a.chain.digest());
            let mut l = a.chain.base_link;
            while let Some(&j) = parent_joint.get(l).filter(|&&j| j != usize::MAX) {
                relevant[j] = true;
                l = def.joints[j].parent;
            }
            for l in arm_links(def, &a.chain) {
                if let Some(&j) = parent_joint.get(l).filter(|&&j| j != usize::MAX) {
                    relevant[j] = true;
                }
            }
        }
        for (j, &on) in relevant.iter().enumerate() {
            if on {
                k.push(j as u64);
                k.push(md.joints.get(j).copied().unwrap_or(0.0).to_bits());
            }
        }
        for g in grasps {
            k.push(atom_bits(g.name));
            k.extend(pose(&g.pose));
            k.push(g.pre_offset.to_bits());
        }
        for b in w.bodies() {
            if w.body_model(b) == Some(robot) {
                continue;
            }
            match b {
                BodyId::Object(i) => {
                    let o = &w.objects[i];
                    k.push(i as u64);
                    k.push(o.attached.map_or(0, |a| atom_bits(a.model)));
                }
                BodyId::Link(m, l) => {
                    k.push(((m as u64) << 32) | l as u64);
                }
            }
            k.extend(pose(&w.body_pose(b)));
            if let Some(g) = w.body_geometry(b) {
                addresses.push(std::sync::Arc::as_ptr(g) as u64);
                held.push(g.clone());
            }
        }
        let seed = fnv(&k);
        k.extend(addresses);
        BlockingKey {
            bits: k,
            seed,
            held,
        }
    }
}

/// [`Blocking::key`]'s answer.
pub struct BlockingKey {
    /// The question as bits, the geometries' addresses last.
    pub bits: Vec<u64>,
    /// The seed of the search's generator: a digest of the bits without the
    /// addresses.
    pub seed: u64,
    /// The geometries the addresses name.
    pub held: Vec<std::sync::Arc<Geometry>>,
}

/// An atom's name as a number (FNV-1a of its text).
fn atom_bits(a: Atom) -> u64 {
    a.name().bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
        (h ^ b as u64).wrapping_mul(0x0100_0000_01b3)
    })
}

/// FNV-1a over 64-bit words.
fn fnv(words: &[u64]) -> u64 {
    words.iter().fold(0xcbf2_9ce4_8422_2325u64, |h, &x| {
        (h ^ x).wrapping_mul(0x0100_0000_01b3)
    })
}

impl Blocking<'_> {
    /// `blocking`: every reaching configuration of every arm and grasp (grasp
    /// and pre-grasp), and the union of what the robot then collides with,
    /// less [`excluded`]. `None` when no configuration exists: blocking is a
    /// question about the reaching configurations (CRAM), so without one there
    /// is no answer.
    pub fn blockers(&self, rng: &mut Rng) -> Option<Vec<BodyId>> {
        let (w, robot, obj) = (self.w, self.robot, self.obj);
        let mut configs = Vec::new();
        for (k, a) in self.arms.iter().enumerate() {
            configs.extend(arm_reaches(
                w,
                robot,
                obj,
                k,
                a,
                self.grasps,
                true,
                false,
                rng,
            ));
        }
        if configs.is_empty() {
            return None;
        }
        let except = excluded(w, robot, obj, self.tol);
        let obstacles = Obstacles::of(w, robot, &except);
        let mut out: Vec<BodyId> = Vec::new();
        for r in &configs {
            let arm = &self.arms[r.arm];
            for q in std::iter::once(&r.q).chain(r.pre_q.as_ref()) {
                for b in collisions_with(w, &obstacles, robot, arm, q, self.tol) {
                    if !out.contains(&b) {
                        out.push(b);
                    }
                }
            }
        }
        out.sort();
        Some(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::chain::tests::kb_pr2;

    #[test]
    fn arm_poses_are_those_of_the_updated_model() {
        let def = kb_pr2();
        let base = Pose::new(
            rapier3d::glamx::DVec3::new(0.3, -1.2, 0.0),
            rapier3d::glamx::DQuat::from_rotation_z(0.7),
        );
        let mut md = Model::new(Atom::new("pr2"), def.clone(), base);
        // A torso raised and the head turned, so the arm's parent is moved.
        for (k, j) in def.joints.iter().enumerate() {
            if j.limited() {
                md.joints[k] = j.lower + 0.37 * (j.upper - j.lower);
            }
        }
        md.update();
        for side in ["r", "l"] {
            let arm = Arm::new(
                &def,
                Atom::new(side),
                "torso_lift_link",
                &format!("{side}_gripper_tool_frame"),
            )
            .expect("arm");
            let mut rng = Rng::seeded(3);
            for _ in 0..20 {
                let q = ik::random_configuration(&arm.chain, &mut rng);
                let mut full = md.clone();
                arm.chain.write(&mut full, &q);
                let (links, poses) = arm_poses(&md, &arm, &q);
                assert!(links.len() > 5);
                assert_eq!(poses, full.links);
            }
        }
    }
}
