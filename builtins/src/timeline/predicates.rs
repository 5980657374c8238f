//! The natives over timelines: the recording primitives plans use
//! (`'$emit_event'/1`, `'$advance_clock'/1`, `projection_time/1`, ...),
//! the task tree's records, and the temporal queries `holds/2,3`,
//! `holds_tt/3` and `occurs/2,3`.
//!
//! `holds` is native: it finds the snapshots of the interval by binary
//! search over the event times and then meta-calls the occasion with the
//! stored world as the current world (through `with_world/2`, whose switch
//! is trailed, so the world is restored on exit, failure, exception and on
//! backtracking into the proof). The occasion's answers enumerate on
//! backtracking like any Prolog goal's, and no Rust recursion is involved.

use super::export::{term_text, Flaw};
use super::store::{Status, Task, Timeline};
use super::{lock, Recording, Shared, TimelineState};
use crate::predicates::ctx;
use crate::terms::{self, num};
use crate::world::snapshots::WorldState;
use crate::world::World;
use envision_interpreter::library::system::Rng;
use envision_interpreter::library::type_check;
use envision_interpreter::machine::copy;
use envision_interpreter::machine::database::NativeFn::Det;
use envision_interpreter::{atoms, Atom, Builtin, Cell, FlatTerm, Machine, PResult, PrologError};
use envision_interpreter::{Culprit, Store};

/// The backtrackable global variable that `with_timeline/2` sets.
const IMPLICIT: &str = "$implicit_timeline";

fn ts(m: &mut Machine) -> &mut TimelineState {
    m.ext::<TimelineState>()
}

/// A `'$timeline'(N)` term.
pub fn timeline_term(m: &mut Machine, n: usize) -> Cell {
    m.heap
        .compound(Atom::new("$timeline"), &[Cell::Int(n as i64)])
}

/// A timeline argument: a live `'$timeline'(N)` handle of this engine.
pub fn timeline_arg(m: &mut Machine, c: Cell) -> PResult<(usize, Shared)> {
    let t = m.deref(c);
    if let Cell::Ref(_) = t {
        return Err(PrologError::Instantiation);
    }
    if let Some((f, 1, a)) = m.heap.functor_of(t) {
        if f.name() == "$timeline" {
            if let Cell::Int(n) = m.deref(m.heap.cell(a)) {
                if n >= 0 {
                    if let Some(tl) = ts(m).get(n as usize) {
                        return Ok((n as usize, tl));
                    }
                }
            }
            return Err(terms::existence("timeline", t, m));
        }
    }
    Err(PrologError::type_err("timeline", t))
}

/// The timeline of the innermost `with_timeline/2`.
fn implicit(m: &mut Machine) -> PResult<(usize, Shared)> {
    match m.bglobals.get(&Atom::new(IMPLICIT)).copied() {
        Some(Cell::Int(n)) if n >= 0 => match ts(m).get(n as usize) {
            Some(tl) => Ok((n as usize, tl)),
            None => {
                let t = timeline_term(m, n as usize);
                Err(terms::existence("timeline", t, m))
            }
        },
        _ => Err(PrologError::Existence(
            Atom::new("timeline"),
            Culprit::Atom(Atom::new("implicit")),
        )),
    }
}

/// Put a snapshot in the engine's world table so that `with_world/2` can
/// make it current: the one place the timeline makes world handles. The
/// handle is owned by the trail like a `world_copy/2` result (reclaimed on
/// backtracking); the snapshot itself stays in the timeline.
fn register_world(m: &mut Machine, w: World) -> usize {
    crate::world::snapshots::adopt(m, w)
}

/// The world handle of event `i` of `tl`, made on first use and again
/// once backtracking has reclaimed the last one (handle numbers are never
/// reused, so a live cached number is this snapshot's).
fn event_world(m: &mut Machine, tl: &Shared, i: usize) -> usize {
    let w = {
        let g = lock(tl);
        match g.events[i].handle {
            Some(h) if m.ext::<WorldState>().worlds.contains(h) => return h,
            _ => g.events[i].world.clone(),
        }
    };
    let h = register_world(m, w);
    lock(tl).events[i].handle = Some(h);
    h
}

// ------------------------------------------------------------ recording

/// `projection_time(-T)`: the running projection's clock; fails outside.
fn projection_time(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    match super::clock(m) {
        Some(t) => Ok(m.unify(args[0], Cell::Flt(t))),
        None => Ok(false),
    }
}

/// `'$emit_event'(+E)`.
fn emit_event(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let e = m.deref(args[0]);
    if let Cell::Ref(_) = e {
        return Err(PrologError::Instantiation);
    }
    super::emit_event(m, e)?;
    Ok(true)
}

/// `'$advance_clock'(+Seconds)`.
fn advance_clock(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let s = terms::non_negative(m, args[0])?;
    super::advance_clock(m, s)?;
    Ok(true)
}

/// `'$record_designator'(+D, +S)`.
fn record_designator(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    super::record_designator(m, args[0], args[1])?;
    Ok(true)
}

/// `timeline_designators(+TL, -Pairs)`.
fn timeline_designators(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let pairs = lock(&tl).designators.clone();
    let mut cells = Vec::with_capacity(pairs.len());
    for (d, s) in &pairs {
        let mut vars = Vec::new();
        let dc = copy::materialize(&mut m.heap, d, &mut vars);
        let mut vars = Vec::new();
        let sc = copy::materialize(&mut m.heap, s, &mut vars);
        cells.push(m.heap.compound(atoms::MINUS, &[dc, sc]));
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[1], l))
}

/// `set_preferred_solutions(+Pairs)`: D-S pairs; replaces the previous set
/// (kept on backtracking, like the program).
fn set_preferred_solutions(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let items = type_check::list_items(&m.heap, args[0])?;
    let mut out = Vec::with_capacity(items.len());
    for it in items {
        let it = m.deref(it);
        match m.heap.functor_of(it) {
            Some((f, 2, a)) if f == atoms::MINUS => {
                let d = copy::flat_of(&m.heap, m.heap.cell(a));
                let s = copy::flat_of(&m.heap, m.heap.cell(a + 1));
                out.push((d, s));
            }
            _ => return Err(PrologError::type_err("pair", it)),
        }
    }
    ts(m).preferred = out;
    Ok(true)
}

/// `'$timeline_new'(+W, -TL)`: a timeline whose `start` event holds a
/// snapshot of world `W`.
fn timeline_new(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let w = terms::world(m, args[0])?;
    let world = m.ext::<WorldState>().worlds[w].clone();
    let n = super::create(m, Timeline::starting_in(world));
    let t = timeline_term(m, n);
    Ok(m.unify(args[1], t))
}

/// `'$projection_enter'(+TL, +Seed)`: events go to TL from now on; with an
/// integer seed the projection draws from a generator of its own.
fn projection_enter(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let saved_rng = match m.deref(args[1]) {
        Cell::Int(s) => {
            let old = m.ext::<Rng>().clone();
            *m.ext::<Rng>() = Rng::seeded(s as u64);
            Some(old)
        }
        _ => None,
    };
    // The seed of the questions later asked of this timeline: what the
    // projection's generator would draw first, without drawing it.
    lock(&tl).seed = m.ext::<Rng>().clone().next_u64();
    ts(m).running.push(Recording {
        timeline: tl,
        clock: 0.0,
        tasks: Vec::new(),
        saved_rng,
        branch: None,
    });
    Ok(true)
}

/// `'$projection_exit'`: the innermost projection is over: its open tasks
/// evaporate, its length is its clock, the caller's generator comes back.
fn projection_exit(m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    if let Some(rec) = ts(m).running.pop() {
        {
            let mut g = lock(&rec.timeline);
            g.evaporate_open(rec.clock);
            g.end = g.end.max(rec.clock).max(g.end_time());
        }
        if let Some(r) = rec.saved_rng {
            *m.ext::<Rng>() = r;
        }
    }
    Ok(true)
}

/// `'$task_begin'(+Goal, -Id)`: open a task under the innermost open one;
/// `Id` is -1 outside a projection.
fn task_begin(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let goal = copy::flat_of(&m.heap, args[0]);
    let id = match ts(m).running.last_mut() {
        None => -1,
        Some(rec) => {
            let parent = rec.tasks.last().copied();
            let id = lock(&rec.timeline).open_task(goal, parent, rec.clock);
            rec.tasks.push(id);
            id as i64
        }
    };
    Ok(m.unify(args[1], Cell::Int(id)))
}

/// `'$task_end'(+Id, +Status, +Error)`: close a task (`Error` is `none`
/// or the error term).
fn task_end(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let Cell::Int(id) = m.deref(args[0]) else {
        return Ok(true);
    };
    if id < 0 {
        return Ok(true);
    }
    let status = match m.deref(args[1]) {
        Cell::Atom(a) if a.name() == "succeeded" => Status::Succeeded,
        Cell::Atom(a) if a.name() == "evaporated" => Status::Evaporated,
        _ => Status::Failed,
    };
    let err = match m.deref(args[2]) {
        Cell::Atom(a) if a.name() == "none" => None,
        e => Some(copy::flat_of(&m.heap, e)),
    };
    let id = id as usize;
    if let Some(rec) = ts(m).running.last_mut() {
        if let Some(k) = rec.tasks.iter().rposition(|&t| t == id) {
            rec.tasks.truncate(k);
        }
        lock(&rec.timeline).close_task(id, status, rec.clock, err);
    }
    Ok(true)
}

/// A `'$task'(N)` term.
fn task_term(m: &mut Machine, n: usize) -> Cell {
    m.heap.compound(Atom::new("$task"), &[Cell::Int(n as i64)])
}

fn put_flat(m: &mut Machine, t: &FlatTerm) -> Cell {
    let mut vars = Vec::new();
    copy::materialize(&mut m.heap, t, &mut vars)
}

/// `'$tasks'(+TL, -List)`: `task(Id, Goal, Parent, Start, End, Status,
/// Error)` terms, in start order (`Parent` and `Error` are `none` when
/// there is none).
fn tasks(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let tasks = lock(&tl).tasks.clone();
    let cells: Vec<Cell> = (0..tasks.len())
        .map(|i| task_record(m, &tasks[i], i))
        .collect();
    let l = m.heap.list(&cells);
    Ok(m.unify(args[1], l))
}

/// `'$task'(+TL, +Id, -Record)`: the `task/7` record of one task
/// (`'$task'(N)`), without building the others': `task_goal/2` and its
/// kin ask about one task at a time, and a flaw asks them once per task of
/// a loop over the tasks. Fails for an Id that is no task of TL.
fn one_task(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let id = m.deref(args[1]);
    let Some((f, 1, a)) = m.heap.functor_of(id) else {
        return Ok(false);
    };
    let Cell::Int(n) = m.deref(m.heap.cell(a)) else {
        return Ok(false);
    };
    if f.name() != "$task" || n < 0 {
        return Ok(false);
    }
    let Some(t) = lock(&tl).tasks.get(n as usize).cloned() else {
        return Ok(false);
    };
    let r = task_record(m, &t, n as usize);
    Ok(m.unify(args[2], r))
}

/// The `task/7` record of task `i`.
fn task_record(m: &mut Machine, t: &Task, i: usize) -> Cell {
    let none = Cell::Atom(Atom::new("none"));
    let id = task_term(m, i);
    let goal = put_flat(m, &t.goal);
    let parent = match t.parent {
        Some(p) => task_term(m, p),
        None => none,
    };
    let end = Cell::Flt(t.end.unwrap_or(t.start));
    let err = match &t.error {
        Some(e) => put_flat(m, e),
        None => none,
    };
    let st = Cell::Atom(Atom::new(t.status.name()));
    m.heap.compound(
        Atom::new("task"),
        &[id, goal, parent, Cell::Flt(t.start), end, st, err],
    )
}

/// `timeline_events(+TL, -List)`: `T-Event` pairs in time order.
fn timeline_events(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let evs: Vec<(f64, FlatTerm)> = lock(&tl)
        .events
        .iter()
        .map(|e| (e.time, e.term.clone()))
        .collect();
    let mut cells = Vec::with_capacity(evs.len());
    for (t, e) in &evs {
        let ec = put_flat(m, e);
        cells.push(m.heap.compound(atoms::MINUS, &[Cell::Flt(*t), ec]));
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[1], l))
}

/// `timeline_end(+TL, -T)`: the projection's length (its clock at the end,
/// at least the last event's time).
fn timeline_end(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let t = {
        let g = lock(&tl);
        g.end.max(g.end_time())
    };
    Ok(m.unify(args[1], Cell::Flt(t)))
}

/// `timeline_free(+TL)`: drop a timeline and its snapshots.
fn timeline_free(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (n, _) = timeline_arg(m, args[0])?;
    ts(m).drop_timeline(n);
    Ok(true)
}

/// `'$implicit_timeline'(-N)`: the handle number `with_timeline/2` set, or
/// -1.
fn implicit_timeline(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let n = match m.bglobals.get(&Atom::new(IMPLICIT)).copied() {
        Some(Cell::Int(n)) => n,
        _ => -1,
    };
    Ok(m.unify(args[0], Cell::Int(n)))
}

/// `'$set_implicit_timeline'(+TL)`: a handle, or a number from
/// `'$implicit_timeline'/1`; undone on backtracking.
fn set_implicit_timeline(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "with_timeline", 2);
    let n = match m.deref(args[0]) {
        Cell::Int(n) => n,
        _ => timeline_arg(m, args[0])?.0 as i64,
    };
    m.set_bglobal(Atom::new(IMPLICIT), Cell::Int(n));
    Ok(true)
}

// ------------------------------------------------------------ queries

/// The three interval forms of the contract.
enum Interval {
    At(f64),
    During(f64, f64),
    Throughout(f64, f64),
}

fn interval(m: &mut Machine, c: Cell) -> PResult<Interval> {
    let t = m.deref(c);
    match t {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Int(_) | Cell::Flt(_) | Cell::Big(_) => return Ok(Interval::At(num(m, t)?)),
        _ => {}
    }
    let bad = || PrologError::domain_err("interval", t);
    let (f, n, a) = m.heap.functor_of(t).ok_or_else(bad)?;
    match (f.name(), n) {
        ("at", 1) => Ok(Interval::At(num(m, m.heap.cell(a))?)),
        ("during", 2) | ("throughout", 2) => {
            let t0 = num(m, m.heap.cell(a))?;
            let t1 = num(m, m.heap.cell(a + 1))?;
            if t1 < t0 || t0.is_nan() || t1.is_nan() {
                return Err(bad());
            }
            Ok(if f.name() == "during" {
                Interval::During(t0, t1)
            } else {
                Interval::Throughout(t0, t1)
            })
        }
        _ => Err(bad()),
    }
}

fn check_callable(m: &Machine, g: Cell) -> PResult<Cell> {
    match m.deref(g) {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        g @ (Cell::Atom(_) | Cell::Cmp(_)) => Ok(g),
        g => Err(PrologError::type_err("callable", g)),
    }
}

/// Prove `goal` in the snapshots of `iv`.
fn holds_in(m: &mut Machine, goal: Cell, iv: Interval, tl: &Shared) -> PResult<bool> {
    let goal = check_callable(m, goal)?;
    let (range, helper) = {
        let g = lock(tl);
        match iv {
            Interval::At(t) => match g.at(t) {
                Some(i) => (i..i + 1, "with_world"),
                None => return Ok(false),
            },
            Interval::During(t0, t1) => (g.during(t0, t1), "$holds_during"),
            Interval::Throughout(t0, t1) => (g.during(t0, t1), "$holds_throughout"),
        }
    };
    if range.is_empty() {
        return Ok(false);
    }
    // Each world's question runs on a generator of its own, seeded from the
    // timeline and the event (`'$with_seed'/2`, prelude), so that a flaw
    // found by `blocking/4`'s IK is the same whatever was asked before.
    let g = if helper == "with_world" {
        let seed = lock(tl).query_seed(range.start);
        let h = event_world(m, tl, range.start);
        let w = terms::world_term(m, h);
        let s = seed_cell(m, seed);
        m.heap.compound(Atom::new("$holds_at"), &[s, w, goal])
    } else {
        // An event that changed nothing (`action_started`, most
        // perceptions) stores the very world of the event before it
        // (copy-on-write: the same shared parts); it would give the same
        // answers again, so only the first of such a run is asked.
        let keep: Vec<(usize, u64)> = {
            let g = lock(tl);
            let first = range.start;
            range
                .filter(|&i| i == first || !same_world(&g.events[i - 1].world, &g.events[i].world))
                .map(|i| (i, g.query_seed(i)))
                .collect()
        };
        let mut ws = Vec::with_capacity(keep.len());
        for (i, seed) in keep {
            let h = event_world(m, tl, i);
            let w = terms::world_term(m, h);
            let s = seed_cell(m, seed);
            ws.push(m.heap.compound(Atom::new("-"), &[s, w]));
        }
        let l = m.heap.list(&ws);
        m.heap.compound(Atom::new(helper), &[l, goal])
    };
    m.meta_call(g)?;
    Ok(true)
}

/// A 64-bit seed as a Prolog integer (its bits, as `i64`).
fn seed_cell(_m: &mut Machine, seed: u64) -> Cell {
    Cell::Int(seed as i64)
}

/// `'$rng_state'(-State)`: the engine's generator as `rng(A, B, C, D)`.
fn rng_state(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let st = m.ext::<Rng>().state();
    let ws: Vec<Cell> = st.iter().map(|&w| Cell::Int(w as i64)).collect();
    let t = m.heap.compound(Atom::new("rng"), &ws);
    Ok(m.unify(args[0], t))
}

/// `'$rng_set'(+State)`: put the generator in `rng(A, B, C, D)` (from
/// `'$rng_state'/1`) or `seed(S)`; undone on backtracking, so that a goal
/// run between two of these (`'$with_seed'/2`) draws from its own stream
/// and the caller's comes back on exit, on failure and on an exception.
fn rng_set(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let t = m.deref(args[0]);
    let bad = || PrologError::domain_err("rng_state", t);
    let (f, n, a) = m.heap.functor_of(t).ok_or_else(bad)?;
    let word = |m: &Machine, k: u32| match m.deref(m.heap.cell(a + k)) {
        Cell::Int(v) => Ok(v as u64),
        _ => Err(bad()),
    };
    let new = match (f.name(), n) {
        ("seed", 1) => Rng::seeded(word(m, 0)?),
        ("rng", 4) => Rng::from_state([word(m, 0)?, word(m, 1)?, word(m, 2)?, word(m, 3)?]),
        _ => return Err(bad()),
    };
    let old = std::mem::replace(m.ext::<Rng>(), new);
    m.push_undo(Box::new(move |m: &mut Machine| *m.ext::<Rng>() = old));
    Ok(true)
}

/// Are two snapshots the same world value (their shared parts the same)?
fn same_world(a: &World, b: &World) -> bool {
    std::sync::Arc::ptr_eq(&a.objects, &b.objects) && std::sync::Arc::ptr_eq(&a.models, &b.models)
}

/// `holds(:Occasion, +Interval, +TL)`.
fn holds3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[2])?;
    let iv = interval(m, args[1])?;
    holds_in(m, args[0], iv, &tl)
}

/// `holds(:Occasion, +Interval)` over the implicit timeline.
fn holds2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = implicit(m)?;
    let iv = interval(m, args[1])?;
    holds_in(m, args[0], iv, &tl)
}

/// `holds_tt(:Occasion, [T0, T1], +TL)`: holds throughout [T0, T1).
fn holds_tt(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[2])?;
    let t = m.deref(args[1]);
    let items = match type_check::list_items(&m.heap, t) {
        Ok(v) if v.len() == 2 => v,
        _ => return Err(PrologError::domain_err("interval", t)),
    };
    let (t0, t1) = (num(m, items[0])?, num(m, items[1])?);
    if t1 < t0 || t0.is_nan() || t1.is_nan() {
        return Err(PrologError::domain_err("interval", t));
    }
    holds_in(m, args[0], Interval::Throughout(t0, t1), &tl)
}

/// The events that could match `occurs(E, T)`, as `T-E` pairs on the heap,
/// then a meta-call of `'$timeline_member'/2` to enumerate them.
fn occurs_in(m: &mut Machine, ev: Cell, t: Cell, tl: &Shared) -> PResult<bool> {
    let t = m.deref(t);
    let time = match t {
        Cell::Ref(_) => None,
        _ => Some(num(m, t)?),
    };
    // A bound event narrows by name and arity before anything is copied.
    let key = match m.deref(ev) {
        Cell::Atom(a) => Some((a, 0)),
        e => m.heap.functor_of(e).map(|(f, n, _)| (f, n)),
    };
    let picked: Vec<(f64, FlatTerm)> = {
        let g = lock(tl);
        let range = match time {
            Some(x) => {
                g.events.partition_point(|e| e.time < x)..g.events.partition_point(|e| e.time <= x)
            }
            None => 0..g.events.len(),
        };
        g.events[range]
            .iter()
            .filter(|e| {
                key.is_none_or(|k| {
                    let r = e.term.root();
                    match r {
                        Cell::Atom(a) => k == (a, 0),
                        _ => e.term.functor_of(r).map(|(f, n, _)| (f, n)) == Some(k),
                    }
                })
            })
            .map(|e| (e.time, e.term.clone()))
            .collect()
    };
    let mut cells = Vec::with_capacity(picked.len());
    for (et, e) in &picked {
        let ec = put_flat(m, e);
        let tc = if time.is_some() { t } else { Cell::Flt(*et) };
        cells.push(m.heap.compound(atoms::MINUS, &[tc, ec]));
    }
    if cells.is_empty() {
        return Ok(false);
    }
    let l = m.heap.list(&cells);
    let pair = m.heap.compound(atoms::MINUS, &[t, ev]);
    let g = m.heap.compound(Atom::new("member"), &[pair, l]);
    m.meta_call(g)?;
    Ok(true)
}

/// `occurs(?Event, ?T, +TL)`.
fn occurs3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[2])?;
    occurs_in(m, args[0], args[1], &tl)
}

/// `occurs(?Event, ?T)` over the implicit timeline.
fn occurs2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = implicit(m)?;
    occurs_in(m, args[0], args[1], &tl)
}

/// `'$attachments'(-Pairs)`: `Object-link(Model, Link)` for every attached
/// object of the current world (for `object_in_hand/1`).
fn attachments(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let pairs: Vec<(Atom, Atom, Atom)> = {
        let w = m.ext::<WorldState>().current_world();
        w.objects
            .iter()
            .filter_map(|o| {
                let a = o.attached?;
                let mi = w.find_model(a.model)?;
                let link = w.models[mi].def.links.get(a.link)?.name;
                Some((o.name, a.model, link))
            })
            .collect()
    };
    let mut cells = Vec::with_capacity(pairs.len());
    for (o, md, l) in pairs {
        let lt = m
            .heap
            .compound(Atom::new("link"), &[Cell::Atom(md), Cell::Atom(l)]);
        cells.push(m.heap.compound(atoms::MINUS, &[Cell::Atom(o), lt]));
    }
    let l = m.heap.list(&cells);
    Ok(m.unify(args[0], l))
}

// ------------------------------------------------------------ exports

fn write_file(m: &mut Machine, file: Cell, text: &str) -> PResult<bool> {
    let name = terms::text(m, file)?;
    std::fs::write(&name, text).map_err(|_| terms::cannot_open(m, file))?;
    Ok(true)
}

/// `timeline_json(+TL, +File)`.
fn timeline_json(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner()).clone();
    let text = super::export::json(&lock(&tl), &ops);
    write_file(m, args[1], &text)
}

/// The `flaws(List)` option of `timeline_svg/3`.
fn flaw_option(m: &mut Machine, opts: Cell, tl: &Timeline) -> PResult<Vec<Flaw>> {
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner()).clone();
    let mut out = Vec::new();
    for o in type_check::list_items(&m.heap, opts)? {
        let o = m.deref(o);
        let bad = || PrologError::domain_err("timeline_svg_option", o);
        let (f, n, a) = m.heap.functor_of(o).ok_or_else(bad)?;
        if f.name() != "flaws" || n != 1 {
            return Err(bad());
        }
        for fl in type_check::list_items(&m.heap, m.heap.cell(a))? {
            let fl = m.deref(fl);
            match m.heap.functor_of(fl) {
                Some((f, 3, a)) if f.name() == "flaw" => {
                    let part = |m: &Machine, k: u32| copy::flat_of(&m.heap, m.heap.cell(a + k));
                    let (name, sev, b) = (part(m, 0), part(m, 1), part(m, 2));
                    out.push(Flaw {
                        name: term_text(&name, &ops),
                        severity: term_text(&sev, &ops),
                        bindings: term_text(&b, &ops),
                        times: super::export::times_in(&b, tl),
                    });
                }
                _ => return Err(PrologError::type_err("flaw", fl)),
            }
        }
    }
    Ok(out)
}

/// `timeline_svg(+TL, +File, +Options)`: options `flaws(List)`.
fn timeline_svg3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let snapshot = lock(&tl).clone();
    let flaws = flaw_option(m, args[2], &snapshot)?;
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner()).clone();
    let text = super::export::svg(&snapshot, &ops, &flaws);
    write_file(m, args[1], &text)
}

/// `timeline_svg(+TL, +File)`.
fn timeline_svg2(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let (_, tl) = timeline_arg(m, args[0])?;
    let ops = m.db.ops.read().unwrap_or_else(|e| e.into_inner()).clone();
    let text = super::export::svg(&lock(&tl), &ops, &[]);
    write_file(m, args[1], &text)
}

/// The timeline predicates.
pub const TIMELINE_PREDICATES: &[Builtin] = &[
    det!(
        "projection_time",
        1,
        projection_time,
        "-number",
        "The running projection's clock in seconds; fails outside a projection."
    ),
    det!(
        "$emit_event",
        1,
        emit_event,
        "+term",
        "Record an event at the projection clock with a snapshot of the current world (nothing outside a projection)."
    ),
    det!(
        "$advance_clock",
        1,
        advance_clock,
        "+number",
        "Advance the projection clock by some seconds (a par/1 branch yields here)."
    ),
    det!(
        "$record_designator",
        2,
        record_designator,
        "+term, +term",
        "Remember a designator's solution on the running timeline."
    ),
    det!(
        "timeline_designators",
        2,
        timeline_designators,
        "+timeline, -list",
        "Designator-Solution pairs a projection used, in order."
    ),
    det!(
        "set_preferred_solutions",
        1,
        set_preferred_solutions,
        "+list",
        "Designator-Solution pairs that resolve/2 tries first from now on."
    ),
    det!(
        "$rng_state",
        1,
        rng_state,
        "-state",
        "The engine's random generator's state, as rng(A, B, C, D)."
    ),
    det!(
        "$rng_set",
        1,
        rng_set,
        "+state",
        "Put the generator in a state from '$rng_state'/1, or seed(S); undone on backtracking."
    ),
    det!(
        "$timeline_new",
        2,
        timeline_new,
        "+world, -timeline",
        "A timeline whose start event holds a snapshot of the world."
    ),
    det!(
        "$projection_enter",
        2,
        projection_enter,
        "+timeline, +term",
        "Start recording into a timeline (optionally with a seed)."
    ),
    det!(
        "$projection_exit",
        0,
        projection_exit,
        "",
        "Stop recording: open tasks evaporate."
    ),
    det!(
        "$task_begin",
        2,
        task_begin,
        "+term, -integer",
        "Open a task of the task tree."
    ),
    det!(
        "$task_end",
        3,
        task_end,
        "+integer, +atom, +term",
        "Close a task of the task tree."
    ),
    det!(
        "$tasks",
        2,
        tasks,
        "+timeline, -list",
        "The task tree as task/7 records."
    ),
    det!(
        "$task",
        3,
        one_task,
        "+timeline, +term, -term",
        "One task's task/7 record."
    ),
    det!(
        "timeline_events",
        2,
        timeline_events,
        "+timeline, -list",
        "The events of a timeline as Time-Event pairs in time order."
    ),
    det!(
        "timeline_end",
        2,
        timeline_end,
        "+timeline, -number",
        "The length of a projection in seconds."
    ),
    det!(
        "timeline_free",
        1,
        timeline_free,
        "+timeline",
        "Drop a timeline and its snapshots; its handle is dead afterwards."
    ),
    det!(
        "$implicit_timeline",
        1,
        implicit_timeline,
        "-integer",
        "The implicit timeline's number, or -1."
    ),
    det!(
        "$set_implicit_timeline",
        1,
        set_implicit_timeline,
        "+term",
        "Set the implicit timeline; undone on backtracking."
    ),
    det!(
        "holds",
        3,
        holds3,
        ":goal, +interval, +timeline",
        "Occasion is true in the timeline's stored world: at(T), during(T0, T1) (at some time), throughout(T0, T1), or a number."
    ),
    det!(
        "holds",
        2,
        holds2,
        ":goal, +interval",
        "holds/3 over the implicit timeline (with_timeline/2)."
    ),
    det!(
        "holds_tt",
        3,
        holds_tt,
        ":goal, +list, +timeline",
        "Occasion holds throughout [T0, T1)."
    ),
    det!(
        "occurs",
        3,
        occurs3,
        "?term, ?number, +timeline",
        "Event happened at time T of the timeline."
    ),
    det!(
        "occurs",
        2,
        occurs2,
        "?term, ?number",
        "occurs/3 over the implicit timeline (with_timeline/2)."
    ),
    det!(
        "$attachments",
        1,
        attachments,
        "-list",
        "Object-link(Model, Link) pairs of the current world."
    ),
    det!(
        "timeline_json",
        2,
        timeline_json,
        "+timeline, +file",
        "Write a timeline's events, task tree and designator solutions as JSON."
    ),
    det!(
        "timeline_svg",
        2,
        timeline_svg2,
        "+timeline, +file",
        "Draw a timeline as SVG: events on a time axis, tasks as bars."
    ),
    det!(
        "timeline_svg",
        3,
        timeline_svg3,
        "+timeline, +file, +list",
        "timeline_svg/2 with options: flaws(List) of flaw(Name, Severity, Bindings) marked in red."
    ),
];
