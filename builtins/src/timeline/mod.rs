//! Timelines: the record of a projection (CRAM's temporal projection,
//! Mösenlechner & Beetz, ICRA 2013) and the temporal queries over it.
//!
//! `store.rs` is the data (events with their world snapshots, the task
//! tree, designator solutions); this module is the engine's table of
//! timelines and the recording interface that plans and process modules
//! write through ([`emit_event`], [`advance_clock`], [`clock`],
//! [`record_designator`], [`preferred_solutions`]): outside a projection
//! they do nothing, so a plan run for real records nothing.
//! `predicates.rs` holds the natives (`holds/2,3`, `occurs/2,3`, the task
//! tree's relations), `export.rs` the JSON and SVG pictures.
//!
//! Timelines are named by `'$timeline'(N)` handles into the engine's
//! [`TimelineState`] table, a [`HandleTable`] with the worlds' reclamation
//! rule (`crate::handles`): [`create`] is the one place an entry is made,
//! owned by the trail (backtracking over the `project/2,3`, `project_all/3`
//! or `'$timeline_new'/2` that made it reclaims it, and its snapshots with
//! it, unless a copy of its handle escaped), and
//! [`TimelineState::drop_timeline`] frees one explicitly. A running timeline is shared (`Arc<Mutex<_>>`) because the
//! branches of `par/1` run in engines of their own and write to it in turn.

pub mod export;
pub mod predicates;
pub mod store;

use crate::handles::{self, HandleTable, Handles};
use crate::projection::par::Branch;
use crate::world::snapshots::WorldState;
use envision_interpreter::library::system::Rng;
use envision_interpreter::machine::copy;
use envision_interpreter::machine::handles::Escape;
use envision_interpreter::{Cell, FlatTerm, Machine, PResult, PrologError};
use std::sync::{Arc, Mutex, MutexGuard};
use store::Timeline;

/// A timeline shared between the engine that owns it and the `par/1`
/// branches writing to it.
pub type Shared = Arc<Mutex<Timeline>>;

/// Lock a timeline; a branch that panicked while holding it left data
/// that is still consistent (every write is one push or insert).
pub fn lock(t: &Shared) -> MutexGuard<'_, Timeline> {
    t.lock().unwrap_or_else(|e| e.into_inner())
}

/// A projection in progress: where its events go and its clock.
pub struct Recording {
    /// The timeline being written.
    pub timeline: Shared,
    /// This projection's (or `par/1` branch's) projection time, seconds.
    pub clock: f64,
    /// Open tasks, innermost last.
    pub tasks: Vec<usize>,
    /// The generator to give back when the projection ends (`seed(N)`
    /// runs it on a generator of its own).
    pub saved_rng: Option<Rng>,
    /// Inside a `par/1` branch: the link to its scheduler.
    pub branch: Option<Branch>,
}

/// The engine's timelines (kept in `m.ext`).
#[derive(Default)]
pub struct TimelineState {
    /// Timelines by handle number.
    pub table: HandleTable<Shared>,
    /// Projections in progress, innermost last.
    pub running: Vec<Recording>,
    /// Designator solutions that `best_projection/3` asked to be tried
    /// first (`set_preferred_solutions/1`).
    pub preferred: Vec<(FlatTerm, FlatTerm)>,
}

/// Put a timeline in the engine's table: its handle number, owned by the
/// trail. The one place a timeline handle is made.
pub fn create(m: &mut Machine, tl: Timeline) -> usize {
    handles::create::<TimelineHandles>(m, Arc::new(Mutex::new(tl)))
}

/// Where the timelines' table is, for the reclamation rule. A running
/// projection holds its timeline itself (`Recording`), so reclaiming the
/// table's entry never stops one.
pub struct TimelineHandles;

impl Handles for TimelineHandles {
    type Value = Shared;
    fn table(m: &mut Machine) -> &mut HandleTable<Shared> {
        &mut m.ext::<TimelineState>().table
    }
}

/// The interpreter's hook for `'$timeline'(N)` copies that escape
/// backtracking.
pub fn timeline_escape(m: &mut Machine, id: i64, how: Escape) {
    handles::escape::<TimelineHandles>(m, id, how)
}

impl TimelineState {
    /// Free a timeline (its snapshots with it) now, whoever holds its
    /// handle; the number is not reused, so a stale handle is an existence
    /// error, never another timeline.
    pub fn drop_timeline(&mut self, n: usize) {
        self.table.free(n);
    }

    /// The timeline named `n`.
    pub fn get(&self, n: usize) -> Option<Shared> {
        self.table.get(n).cloned()
    }
}

fn state(m: &mut Machine) -> &mut TimelineState {
    m.ext::<TimelineState>()
}

/// Inside a projection, record `event` (copied off the heap) at the
/// projection's current clock with a snapshot of the current world as it
/// is now (after the change); outside any projection, do nothing.
pub fn emit_event(m: &mut Machine, event: Cell) -> PResult<()> {
    let Some(rec) = state(m).running.last() else {
        return Ok(());
    };
    let (tl, time) = (rec.timeline.clone(), rec.clock);
    let term = copy::flat_of(&m.heap, event);
    let world = m.ext::<WorldState>().current_world().clone();
    lock(&tl).insert(time, term, world);
    Ok(())
}

/// Advance this projection's (or this `par/1` branch's) clock by `seconds`
/// (not negative); in a branch this is where the branches interleave: the
/// branch hands the world to the scheduler and waits for its turn. Outside
/// a projection, do nothing.
pub fn advance_clock(m: &mut Machine, seconds: f64) -> PResult<()> {
    if !(seconds >= 0.0 && seconds.is_finite()) {
        return Err(PrologError::domain_err(
            "not_less_than_zero",
            Cell::Flt(seconds),
        ));
    }
    let Some(rec) = state(m).running.last_mut() else {
        return Ok(());
    };
    rec.clock += seconds;
    if rec.branch.is_some() {
        crate::projection::par::interleave(m)?;
    }
    Ok(())
}

/// The current projection time; `None` outside a projection.
pub fn clock(m: &mut Machine) -> Option<f64> {
    state(m).running.last().map(|r| r.clock)
}

/// Remember a designator solution on the running timeline (for
/// `best_projection/3`); outside a projection, nothing.
pub fn record_designator(m: &mut Machine, designator: Cell, solution: Cell) -> PResult<()> {
    let Some(rec) = state(m).running.last() else {
        return Ok(());
    };
    let tl = rec.timeline.clone();
    let d = copy::flat_of(&m.heap, designator);
    let s = copy::flat_of(&m.heap, solution);
    lock(&tl).designators.push((d, s));
    Ok(())
}

/// The solutions a previous `set_preferred_solutions/1` (what
/// `best_projection/3` calls) gave for `designator` (a variant of it), in
/// order, to be tried first by `resolve/2`.
pub fn preferred_solutions(m: &mut Machine, designator: Cell) -> Vec<FlatTerm> {
    let d = copy::flat_of(&m.heap, designator);
    state(m)
        .preferred
        .iter()
        .filter(|(k, _)| *k == d)
        .map(|(_, s)| s.clone())
        .collect()
}
