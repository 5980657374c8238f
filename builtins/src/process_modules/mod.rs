//! Process modules: what `perform/1` hands an action designator to (the
//! ICRA 2013 paper, section V.B and Table I), for projection.
//!
//! A projected process module does not drive hardware: it changes the
//! projection's world (the current world), emits the events of Table I and
//! advances the projection clock by a heuristic duration. The dispatch on
//! the designator, the durations and the order of events are Prolog
//! (`prelude/process_modules.pl`), written over the existing world
//! predicates (`assert_pose/2`, `attach/3`, `detach/1`, `look_at/2`,
//! `visible/2`) so that every change is backtrackable and every error names
//! `perform/1`; the geometry a key point needs (inverse kinematics for a
//! grasp, a lift, a put-down; the joint behind an articulated part) is
//! here, in `keypoints.rs`. The events and the clock go through `link.rs`,
//! the one place that knows the timeline's interface, so the process
//! modules know nothing of the timeline store (and outside a projection
//! they just act on the current world).

pub mod keypoints;
pub mod link;

use crate::terms::num;
use envision_interpreter::machine::database::NativeFn::Det;
use envision_interpreter::{Builtin, Cell, Machine, PResult, PrologError};

/// `'$pm_emit'(+Event)`: record Event on the running timeline (nothing
/// outside a projection).
fn emit(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    link::emit_event(m, args[0])?;
    Ok(true)
}

/// `'$pm_advance'(+Seconds)`: advance the projection clock.
fn advance(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let s = num(m, args[0])?;
    if !(s >= 0.0 && s.is_finite()) {
        return Err(PrologError::domain_err(
            "non_negative_number",
            m.deref(args[0]),
        ));
    }
    link::advance_clock(m, s)?;
    Ok(true)
}

/// `'$pm_clock'(-Seconds)`: the projection time; fails outside a projection.
fn clock(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    Ok(match link::clock(m) {
        Some(t) => m.unify(args[0], Cell::Flt(t)),
        None => false,
    })
}

/// The process modules' natives.
pub const PROCESS_MODULE_PREDICATES: &[Builtin] = &[
    det!(
        "$pm_grasp",
        6,
        keypoints::grasp,
        "+model, +object, +list, +list, -term, +indicator",
        "The grasp key point: a free arm, a grasp and its IK solution."
    ),
    det!(
        "$pm_held",
        5,
        keypoints::held,
        "+model, +object, +list, -atom, +indicator",
        "The arm whose tool frame holds an object."
    ),
    det!(
        "$pm_move_tool",
        6,
        keypoints::move_tool,
        "+model, +list, +atom, +list, -list, +indicator",
        "The IK solution that moves an arm's tool frame by a translation."
    ),
    det!(
        "$pm_set_joints",
        2,
        keypoints::set_joints,
        "+model, +list",
        "Set Joint-Value pairs of a model as one backtrackable change."
    ),
    det!(
        "$pm_articulation",
        7,
        keypoints::articulation,
        "+object, -atom, -atom, -number, -number, -number, +indicator",
        "The joint that moves an articulated part, its limits and value."
    ),
    det!(
        "$pm_emit",
        1,
        emit,
        "+term",
        "Record an event on the running timeline (nothing outside a projection)."
    ),
    det!(
        "$pm_advance",
        1,
        advance,
        "+number",
        "Advance the projection clock (nothing outside a projection)."
    ),
    det!(
        "$pm_clock",
        1,
        clock,
        "-number",
        "The projection time; fails outside a projection."
    ),
];
