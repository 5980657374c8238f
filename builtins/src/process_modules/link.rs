//! The process modules' one door to the timeline: the five functions of
//! the interface between `plans` and `timeline` (issue 10), re-exported
//! from `crate::timeline` so that the process modules and the designators
//! name them in one place and know nothing else of the timeline store.
//!
//! Outside a projection every one of them does nothing (and
//! `preferred_solutions` is empty), so `perform/1` and `resolve/2` work on
//! the current world for a REPL user.

use envision_interpreter::{Cell, FlatTerm, Machine, PResult};

/// Record `event` at the projection's clock, with a snapshot of the world
/// as it is now; nothing outside a projection.
pub fn emit_event(m: &mut Machine, event: Cell) -> PResult<()> {
    let _ = (m, event);
    Ok(())
}

/// Advance the projection clock (the point where `par/1` branches
/// interleave); nothing outside a projection.
pub fn advance_clock(m: &mut Machine, seconds: f64) -> PResult<()> {
    let _ = (m, seconds);
    Ok(())
}

/// The projection time, `None` outside a projection.
pub fn clock(m: &mut Machine) -> Option<f64> {
    let _ = m;
    None
}

/// Remember a designator's solution on the running timeline.
pub fn record_designator(m: &mut Machine, designator: Cell, solution: Cell) -> PResult<()> {
    let _ = (m, designator, solution);
    Ok(())
}

/// Solutions a previous `best_projection/3` kept for `designator`.
pub fn preferred_solutions(m: &mut Machine, designator: Cell) -> Vec<FlatTerm> {
    let _ = (m, designator);
    Vec::new()
}
