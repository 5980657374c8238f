//! The manipulation process module's key points: where the arm goes, not
//! how it gets there (the ICRA 2013 paper, section V.B: "we do not perform
//! a complete simulation of a trajectory ... we define key points").
//!
//! A grasp is one key point, the inverse-kinematics solution that puts the
//! tool frame at one of the object type's grasps (`reach::arm_reaches`,
//! the same solver and checks as `reachable/2`); a lift and a put-down
//! move the tool frame by a translation from where it is (the held object
//! keeps its orientation, as a carried cup stays upright). These natives
//! only compute: the joint values come back to Prolog as `Joint-Value`
//! pairs, and `'$pm_set_joints'/2` applies them as one backtrackable
//! change, so a failed action leaves the world as it was.

use crate::kinematics::chain::Chain;
use crate::pose::Pose;
use crate::predicates::{with_world_ref, ws};
use crate::reaching::predicates::{arms, grasps, object, robot, set_ctx};
use crate::reaching::reach::{self, Arm};
use crate::terms::{self, atom, num};
use crate::world::snapshots::WorldState;
use crate::world::{Target, World};
use envision_interpreter::library::system::Rng;
use envision_interpreter::library::type_check::list_items;
use envision_interpreter::{atoms, Atom, Cell, Machine, PResult, PrologError, Store};
use rapier3d::glamx::DVec3;

/// The object a manipulation acts on: a spawned object of `w` (a model or
/// a link cannot be grasped: `type_error(object, X)`).
fn held_object(m: &Machine, w: &World, c: Cell) -> PResult<usize> {
    object(m, w, c)?.ok_or_else(|| PrologError::type_err("object", m.deref(c)))
}

/// Is some object attached to the tip link of `arm` of model `robot`?
fn arm_busy(w: &World, robot: usize, arm: &Arm, except: Option<usize>) -> bool {
    let name = w.models[robot].name;
    w.objects.iter().enumerate().any(|(i, o)| {
        Some(i) != except
            && o.attached
                .as_ref()
                .is_some_and(|a| a.model == name && a.link == arm.chain.tip_link)
    })
}

/// `[Joint-Value, ...]` for the chain's variables at `q`.
fn joint_pairs(m: &mut Machine, w: &World, robot: usize, chain: &Chain, q: &[f64]) -> Cell {
    let def = &w.models[robot].def;
    let cells: Vec<Cell> = chain
        .joints
        .iter()
        .zip(q)
        .map(|(&j, &v)| {
            let n = Cell::Atom(def.joints[j].name);
            m.heap.compound(atoms::MINUS, &[n, Cell::Flt(v)])
        })
        .collect();
    m.heap.list(&cells)
}

/// `'$pm_grasp'(+Robot, +Obj, +Arms, +Grasps, -Solution, +Pred)`: the
/// grasp key point, `grasp(Arm, ToolFrame, GraspName, Joints)`: the first
/// free arm (no object attached to its tool frame) and grasp, in the KB's
/// order, with an IK solution from where the robot stands (the contract's
/// `reachable`: within 1 cm and 0.1 rad, checked by forward kinematics).
/// Fails when no free arm reaches.
pub fn grasp(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let found = with_hand(m, args, 5, |m, w, r, o, arms| -> PResult<Option<Cell>> {
        let gs = grasps(m, args[3])?;
        for (k, a) in arms.iter().enumerate() {
            if arm_busy(w, r, a, None) {
                continue;
            }
            let rng = m.ext::<Rng>();
            let Some(sol) = reach::arm_reaches(w, r, o, k, a, &gs, false, true, rng)
                .into_iter()
                .next()
            else {
                continue;
            };
            let tip = Cell::Atom(w.models[r].def.links[a.chain.tip_link].name);
            let js = joint_pairs(m, w, r, &a.chain, &sol.q);
            let g = Cell::Atom(gs[sol.grasp].name);
            let t = m
                .heap
                .compound(Atom::new("grasp"), &[Cell::Atom(a.name), tip, g, js]);
            return Ok(Some(t));
        }
        Ok(None)
    })?;
    Ok(match found {
        Some(t) => m.unify(args[4], t),
        None => false,
    })
}

/// Run `f` in the current world with the robot, the object and the arms
/// read from `args[0..3]` (`Robot, Obj, Arms`), errors naming the
/// predicate in `args[pred]`: what the manipulation natives share.
fn with_hand<T>(
    m: &mut Machine,
    args: &[Cell],
    pred: usize,
    f: impl FnOnce(&mut Machine, &World, usize, usize, Vec<Arm>) -> PResult<T>,
) -> PResult<T> {
    set_ctx(m, args[pred]);
    let cur = ws(m).current;
    with_world_ref(m, cur, |m, w| -> PResult<T> {
        let r = robot(m, w, args[0])?;
        let o = held_object(m, w, args[1])?;
        let arms = arms(m, w, r, args[2])?;
        f(m, w, r, o, arms)
    })
}

/// `'$pm_held'(+Robot, +Obj, +Arms, -Arm, +Pred)`: the arm of Robot whose
/// tool frame holds Obj (it is attached to that link); fails when none.
pub fn held(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let found = with_hand(m, args, 4, |_, w, r, o, arms| -> PResult<Option<Atom>> {
        let Some(att) = &w.objects[o].attached else {
            return Ok(None);
        };
        if att.model != w.models[r].name {
            return Ok(None);
        }
        Ok(arms
            .iter()
            .find(|a| a.chain.tip_link == att.link)
            .map(|a| a.name))
    })?;
    Ok(match found {
        Some(a) => m.unify(args[3], Cell::Atom(a)),
        None => false,
    })
}

/// A translation: `[DX, DY, DZ]` in the world frame, or `tool([DX, DY,
/// DZ])` in the tool frame (`tool([-0.1, 0, 0])` backs the gripper off
/// along its approach); `true` when in the tool frame.
fn translation(m: &Machine, c: Cell) -> PResult<(DVec3, bool)> {
    let t = m.deref(c);
    if let Some((f, 1, a)) = m.heap.functor_of(t) {
        if f.name() == "tool" {
            return Ok((vector(m, m.heap.cell(a))?, true));
        }
    }
    Ok((vector(m, t)?, false))
}

/// A vector `[X, Y, Z]`.
fn vector(m: &Machine, c: Cell) -> PResult<DVec3> {
    let items = list_items(&m.heap, c)?;
    if items.len() != 3 {
        return Err(PrologError::type_err("vector", m.deref(c)));
    }
    Ok(DVec3::new(
        num(m, items[0])?,
        num(m, items[1])?,
        num(m, items[2])?,
    ))
}

/// `'$pm_move_tool'(+Robot, +Arms, +Arm, +Delta, -Joints, +Pred)`: the key
/// point that moves arm Arm's tool frame by the translation Delta (world
/// frame, or `tool(D)` in the tool frame), its orientation kept: the IK
/// solution seeded from the arm's joints now (a lift raises the tool, a
/// put-down lowers it onto the location, a retreat backs it off). Fails
/// when the arm cannot get there.
pub fn move_tool(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[5]);
    let cur = ws(m).current;
    let name = atom(m, args[2])?;
    let (delta, in_tool) = translation(m, args[3])?;
    let found = with_world_ref(m, cur, |m, w| -> PResult<Option<Cell>> {
        let r = robot(m, w, args[0])?;
        let arms = arms(m, w, r, args[1])?;
        let Some(a) = arms.iter().find(|a| a.name == name) else {
            return Err(PrologError::existence_err("arm", Cell::Atom(name)));
        };
        let md = &w.models[r];
        let base = a.chain.base_pose(md);
        let q0 = a.chain.read(md);
        let now = a.chain.tip_pose(&base, &q0);
        let d = if in_tool { now.q * delta } else { delta };
        let target = Pose::new(now.t + d, now.q);
        let rng = m.ext::<Rng>();
        let Some(q) = reach::solve_checked(&a.chain, &base, &target, &q0, rng) else {
            return Ok(None);
        };
        Ok(Some(joint_pairs(m, w, r, &a.chain, &q)))
    })?;
    Ok(match found {
        Some(t) => m.unify(args[4], t),
        None => false,
    })
}

/// `'$pm_set_joints'(+Robot, +Pairs)`: set the joints named in
/// `[Joint-Value, ...]` and recompute the links once; undone on
/// backtracking as one change (as `assert_joint_state/3` is, joint by
/// joint). An unknown joint is `existence_error(joint, J)`, a fixed one
/// `permission_error(modify, joint, J)`.
pub fn set_joints(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let cur = ws(m).current;
    let (k, pairs) = with_world_ref(m, cur, |m, w| -> PResult<(usize, Vec<(usize, f64)>)> {
        let k = robot(m, w, args[0])?;
        let def = &w.models[k].def;
        let mut out = Vec::new();
        for it in list_items(&m.heap, args[1])? {
            let t = m.deref(it);
            let Some((f, 2, a)) = m.heap.functor_of(t) else {
                return Err(PrologError::type_err("pair", t));
            };
            if f != atoms::MINUS {
                return Err(PrologError::type_err("pair", t));
            }
            let jn = atom(m, m.heap.cell(a))?;
            let v = num(m, m.heap.cell(a + 1))?;
            let Some(&j) = def.joint_index.get(&jn) else {
                return Err(PrologError::existence_err("joint", Cell::Atom(jn)));
            };
            if !def.joints[j].movable() {
                return Err(PrologError::permission_err(
                    "modify",
                    "joint",
                    Cell::Atom(jn),
                ));
            }
            out.push((j, v));
        }
        Ok((k, out))
    })?;
    let md = ws(m).worlds[cur].model_mut(k);
    let name = md.name;
    let old: Vec<(usize, f64)> = pairs.iter().map(|&(j, _)| (j, md.joints[j])).collect();
    let before = md.state();
    for &(j, v) in &pairs {
        md.joints[j] = v;
    }
    let changed: Vec<usize> = pairs.iter().map(|&(j, _)| j).collect();
    md.update_joints(&changed);
    m.push_undo(Box::new(move |m: &mut Machine| {
        if let Some(w) = m.ext::<WorldState>().worlds.get_mut(cur) {
            // By name and checked: the model may have been replaced since.
            if let Some(k) = w.find_model(name) {
                let md = w.model_mut(k);
                for &(j, v) in old.iter().rev() {
                    if let Some(x) = md.joints.get_mut(j) {
                        *x = v;
                    }
                }
                md.restore_links(before);
            }
        }
    }));
    Ok(true)
}

/// The joint behind an articulated part: model, joint, lower and upper
/// limit, value.
type Articulation = (Atom, Atom, f64, f64, f64);

/// `'$pm_articulation'(+Part, -Model, -Joint, -Lower, -Upper, -Value, +Pred)`:
/// the joint that moves an articulated part (a link, or an alias of one):
/// the first movable joint on the way from the link to its model's root
/// (a drawer's handle moves with the drawer's prismatic joint), with its
/// limits and value. A part with no movable joint above it is
/// `domain_error(articulated_part, Part)`; anything but a link
/// `type_error(link, Part)`.
pub fn articulation(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_ctx(m, args[6]);
    let cur = ws(m).current;
    let found = with_world_ref(m, cur, |m, w| -> PResult<Option<Articulation>> {
        let Target::Link(k, l) = terms::target(m, w, args[0])? else {
            return Err(PrologError::type_err("link", m.deref(args[0])));
        };
        let md = &w.models[k];
        let def = &md.def;
        let mut link = l;
        // Each step goes one link up; a tree has at most as many joints.
        for _ in 0..=def.joints.len() {
            let Some(j) = def.joints.iter().position(|j| j.child == link) else {
                return Ok(None);
            };
            let jd = &def.joints[j];
            if jd.movable() {
                let (lo, hi) = if jd.limited() {
                    (jd.lower, jd.upper)
                } else {
                    (-std::f64::consts::PI, std::f64::consts::PI)
                };
                return Ok(Some((md.name, jd.name, lo, hi, md.joints[j])));
            }
            link = jd.parent;
        }
        Ok(None)
    })?;
    let Some((model, joint, lo, hi, v)) = found else {
        return Err(PrologError::domain_err(
            "articulated_part",
            m.deref(args[0]),
        ));
    };
    Ok(m.unify(args[1], Cell::Atom(model))
        && m.unify(args[2], Cell::Atom(joint))
        && m.unify(args[3], Cell::Flt(lo))
        && m.unify(args[4], Cell::Flt(hi))
        && m.unify(args[5], Cell::Flt(v)))
}
