//! Designators' memory across projections: the natives `resolve/2`
//! (`prelude/designators.pl`) uses to record each solution it gives on the
//! running timeline and to try first the solutions a `best_projection/3`
//! kept (the ICRA 2013 paper, section III: "If the solutions in one episode
//! are better than the previous ones, they are cached and used by the
//! actual plan").
//!
//! Resolution itself is Prolog: sampling (`poses_on/3`,
//! `poses_for_reaching/3`, `poses_for_seeing/3`) and validation with
//! tentative, backtrackable world changes are what Prolog's backtracking
//! does best, and the limits are counted there.

use crate::process_modules::link;
use envision_interpreter::machine::copy;
use envision_interpreter::machine::database::NativeFn::Det;
use envision_interpreter::{Builtin, Cell, Machine, PResult};

/// `'$designator_record'(+Designator, +Solution)`.
fn record(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    link::record_designator(m, args[0], args[1])?;
    Ok(true)
}

/// `'$designator_preferred'(+Designator, -Solutions)`: the solutions kept
/// for a variant of Designator, in order (`[]` when none).
fn preferred(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let sols = link::preferred_solutions(m, args[0]);
    let mut cells = Vec::with_capacity(sols.len());
    for s in &sols {
        let mut vars = Vec::new();
        cells.push(copy::materialize(&mut m.heap, s, &mut vars));
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[1], l))
}

/// The designator natives.
pub const DESIGNATOR_PREDICATES: &[Builtin] = &[
    det!(
        "$designator_record",
        2,
        record,
        "+term, +term",
        "Record a designator's solution on the running timeline."
    ),
    det!(
        "$designator_preferred",
        2,
        preferred,
        "+term, -list",
        "Solutions kept for a designator by best_projection/3."
    ),
];
