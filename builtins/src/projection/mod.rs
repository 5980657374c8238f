//! Projection: running a plan on a private copy of the world and recording
//! its timeline (`project/2,3`, written in `prelude/timeline.pl` over the
//! recording natives of `timeline/`), many projections at once in threads
//! (`project_all/3,4`, here), and concurrent branches in projection time
//! (`par/1`, `par.rs`).
//!
//! `project_all` runs each projection in an engine of its own over the
//! shared program, each starting from a copy of the caller's current world
//! and flags, with a seed drawn in order from the caller's generator (or
//! from `seed(S)`), so projection `i` is the same whatever the thread count
//! and whichever thread ran it; the timelines come back into the caller's
//! table in projection order.

pub mod par;

use crate::predicates::ctx;
use crate::timeline::predicates::timeline_term;
use crate::timeline::store::Timeline;
use crate::timeline::{lock, TimelineState};
use crate::world::snapshots::WorldState;
use envision_interpreter::library::system::Rng;
use envision_interpreter::library::type_check;
use envision_interpreter::machine::copy;
use envision_interpreter::machine::database::NativeFn::Det;
use envision_interpreter::{Atom, Builtin, Cell, FlatTerm, Machine, PResult, PrologError, Store};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Mutex;

/// `'$callable'(+Goal, +Name/Arity)`: a plan must be callable; the error
/// names the public predicate.
fn callable(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    name_from(m, args[1]);
    match m.deref(args[0]) {
        Cell::Ref(_) => Err(PrologError::Instantiation),
        Cell::Atom(_) | Cell::Cmp(_) => Ok(true),
        g => Err(PrologError::type_err("callable", g)),
    }
}

/// Set the error context from a `Name/Arity` term.
fn name_from(m: &mut Machine, c: Cell) {
    let c = m.deref(c);
    if let Some((_, 2, a)) = m.heap.functor_of(c) {
        if let (Cell::Atom(n), Cell::Int(k)) =
            (m.deref(m.heap.cell(a)), m.deref(m.heap.cell(a + 1)))
        {
            m.cur_pred = (n, k as u32);
        }
    }
}

/// The options of `project/3` and `project_all/4`.
#[derive(Default)]
struct Options {
    seed: Option<i64>,
    world: Option<Cell>,
    threads: Option<usize>,
}

fn options(m: &mut Machine, c: Cell, allowed: &[&str]) -> PResult<Options> {
    let mut o = Options::default();
    for it in type_check::list_items(&m.heap, c)? {
        let it = m.deref(it);
        let bad = || PrologError::domain_err("projection_option", it);
        let (f, n, a) = m.heap.functor_of(it).ok_or_else(bad)?;
        if n != 1 || !allowed.contains(&f.name()) {
            return Err(bad());
        }
        let v = m.deref(m.heap.cell(a));
        match (f.name(), v) {
            ("seed", Cell::Int(s)) => o.seed = Some(s),
            ("threads", Cell::Int(k)) if k >= 1 => o.threads = Some(k as usize),
            ("world", w) => o.world = Some(w),
            (_, Cell::Ref(_)) => return Err(PrologError::Instantiation),
            _ => return Err(bad()),
        }
    }
    Ok(o)
}

/// `'$project_options'(+Opts, -W, -Seed)`: the world to copy (the current
/// one unless `world(W)`) and the seed (`none` unless `seed(N)`).
fn project_options(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    ctx(m, "project", 3);
    let o = options(m, args[0], &["seed", "world"])?;
    let w = match o.world {
        Some(w) => {
            let i = crate::terms::world(m, w)?;
            crate::terms::world_term(m, i)
        }
        None => {
            let i = m.ext::<WorldState>().current;
            crate::terms::world_term(m, i)
        }
    };
    let s = match o.seed {
        Some(s) => Cell::Int(s),
        None => Cell::Atom(Atom::new("none")),
    };
    Ok(m.unify(args[1], w) && m.unify(args[2], s))
}

/// What each worker starts a projection from.
struct Start {
    plan: FlatTerm,
    world: WorldState,
    preferred: Vec<(FlatTerm, FlatTerm)>,
}

/// One projection in a worker engine: its timeline (snapshot handles
/// cleared, since they named the worker's worlds).
fn project_one(m: &mut Machine, start: &Start, seed: u64) -> PResult<Timeline> {
    *m.ext::<WorldState>() = start.world.clone();
    *m.ext::<TimelineState>() = TimelineState {
        preferred: start.preferred.clone(),
        ..Default::default()
    };
    let mut vars = Vec::new();
    let plan = copy::materialize(&mut m.heap, &start.plan, &mut vars);
    let tl = m.heap.new_var();
    // Seeds are drawn as u64 and passed as Prolog integers bit for bit.
    let opts = {
        let s = m
            .heap
            .compound(Atom::new("seed"), &[Cell::Int(seed as i64)]);
        m.heap.list(&[s])
    };
    let g = m.heap.compound(Atom::new("project"), &[plan, opts, tl]);
    let ok = m.solve_once(g);
    // Taken before the reset: undoing the query's trail reclaims what it
    // made, the timeline of `project/3` too.
    let st = std::mem::take(m.ext::<TimelineState>());
    m.reset();
    ok?;
    let shared = st.table.into_values().into_iter().next();
    let mut t = match shared {
        Some(s) => std::mem::take(&mut *lock(&s)),
        None => Timeline::default(),
    };
    for e in &mut t.events {
        e.handle = None;
    }
    Ok(t)
}

/// `project_all(:Plan, +N, -Timelines)` and `project_all(:Plan, +N,
/// +Options, -Timelines)` with `threads(K)` and `seed(S)`.
fn project_all(m: &mut Machine, args: &[Cell], opts: Option<Cell>) -> PResult<bool> {
    let plan = m.deref(args[0]);
    match plan {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(_) | Cell::Cmp(_) => {}
        _ => return Err(PrologError::type_err("callable", plan)),
    }
    let n = match m.deref(args[1]) {
        Cell::Int(n) if n >= 0 => n as usize,
        Cell::Int(_) => {
            return Err(PrologError::domain_err(
                "not_less_than_zero",
                m.deref(args[1]),
            ))
        }
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        c => return Err(PrologError::type_err("integer", c)),
    };
    let o = match opts {
        Some(c) => options(m, c, &["seed", "threads"])?,
        None => Options::default(),
    };
    let seeds: Vec<u64> = match o.seed {
        Some(s) => {
            let mut r = Rng::seeded(s as u64);
            (0..n).map(|_| r.next_u64()).collect()
        }
        None => (0..n).map(|_| m.ext::<Rng>().next_u64()).collect(),
    };
    let threads = o
        .threads
        .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |k| k.get()))
        .clamp(1, n.max(1));
    let ws = {
        let st = m.ext::<WorldState>();
        WorldState::starting_with(st.current_world().clone(), st.flags.clone())
    };
    let start = Start {
        plan: copy::flat_of(&m.heap, plan),
        world: ws,
        preferred: m.ext::<TimelineState>().preferred.clone(),
    };
    let results: Mutex<Vec<Option<PResult<Timeline>>>> = Mutex::new((0..n).map(|_| None).collect());
    let next = AtomicUsize::new(0);
    let done = AtomicUsize::new(0);
    let progress = std::io::stderr().is_terminal() && n > 1;
    let db = m.db.clone();
    std::thread::scope(|s| {
        for _ in 0..threads {
            let (db, start, seeds, results, next, done) =
                (db.clone(), &start, &seeds, &results, &next, &done);
            s.spawn(move || {
                // With several workers, each casts its own rays (see
                // `casting_alone`); a single worker may share them out.
                let work = || {
                    let mut w = Machine::new(db);
                    loop {
                        let i = next.fetch_add(1, Ordering::SeqCst);
                        if i >= n {
                            break;
                        }
                        let r = project_one(&mut w, start, seeds[i]);
                        results.lock().unwrap_or_else(|e| e.into_inner())[i] = Some(r);
                        let k = done.fetch_add(1, Ordering::SeqCst) + 1;
                        if progress {
                            eprint!("\rproject_all: {k}/{n} projections");
                        }
                    }
                };
                if threads > 1 {
                    crate::seeing::raycast::casting_alone(work)
                } else {
                    work()
                }
            });
        }
    });
    if progress {
        eprintln!();
    }
    let results = results.into_inner().unwrap_or_else(|e| e.into_inner());
    let mut handles = Vec::with_capacity(n);
    for r in results {
        let t = match r {
            Some(Ok(t)) => t,
            Some(Err(e)) => return Err(e),
            None => return Err(PrologError::Resource(Atom::new("threads"))),
        };
        let h = crate::timeline::create(m, t);
        handles.push(timeline_term(m, h));
    }
    let l = m.heap.list(&handles);
    let out = if opts.is_some() { args[3] } else { args[2] };
    Ok(m.unify(out, l))
}

fn project_all3(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    project_all(m, args, None)
}

fn project_all4(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    project_all(m, args, Some(args[2]))
}

/// The projection predicates.
pub const PROJECTION_PREDICATES: &[Builtin] = &[
    det!(
        "$callable",
        2,
        callable,
        "+term, +indicator",
        "Check that a plan is callable, naming the predicate in the error."
    ),
    det!(
        "$project_options",
        3,
        project_options,
        "+list, -world, -term",
        "The world and seed of project/3's options."
    ),
    det!(
        "project_all",
        3,
        project_all3,
        ":goal, +integer, -list",
        "N projections of a plan in parallel threads, each with its own seed; their timelines in order."
    ),
    det!(
        "project_all",
        4,
        project_all4,
        ":goal, +integer, +list, -list",
        "project_all/3 with options threads(K) and seed(S)."
    ),
    det!(
        "$par",
        1,
        par::par,
        "+list",
        "Run the branches of par/1 in projection time (fails outside a projection)."
    ),
];
