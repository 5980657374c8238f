//! `par/1` inside a projection: branches that run concurrently in
//! projection time, as a deterministic discrete-event interleaving.
//!
//! Each branch is an engine of its own on a thread of its own, over the
//! shared program, but only one runs at a time: the scheduler (the engine
//! that called `par/1`, blocked in the native) hands the one world to the
//! branch whose clock is smallest (ties go to the earlier branch), which
//! runs until its next `advance_clock` and hands the world back. So a
//! perception in one branch sees what the others did before its clock,
//! never after, and a run is the same whatever the threads' timing.
//! Events go to the one shared timeline at each branch's own clock (the
//! store inserts them by time). Each branch's tasks are subtasks of the
//! `par` task. At the end the parent's clock is the latest branch's, the
//! bindings each branch made are copied back in branch order, and the
//! parent's world is the shared world (restored on backtracking).
//! If a branch fails or raises, the others are stopped at their next
//! `advance_clock` (their open tasks evaporate) and `par/1` fails or
//! raises the first error.

use crate::timeline::{Recording, TimelineState};
use crate::world::snapshots::WorldState;
use crate::world::World;
use envision_interpreter::library::system::Rng;
use envision_interpreter::library::type_check;
use envision_interpreter::machine::copy;
use envision_interpreter::{Atom, Cell, FlatTerm, Machine, PResult, PrologError};
use std::sync::mpsc::{channel, Receiver, Sender};

/// What the scheduler tells a branch.
enum Turn {
    /// Run on with this world until the next `advance_clock`.
    Run(World),
    /// Stop: another branch failed at this time.
    Abort(f64),
}

/// How a branch ended.
enum Outcome {
    /// It succeeded: the goal as it was bound.
    Proved(FlatTerm),
    /// It failed.
    Failed,
    /// It raised this ball.
    Raised(FlatTerm),
}

/// What a branch tells the scheduler.
enum Report {
    /// It advanced its clock to this time and waits for its turn.
    Yield(f64, World),
    /// It is over.
    Done(f64, World, Outcome),
}

/// A branch's end of the link to its scheduler (in its [`Recording`]).
pub struct Branch {
    index: usize,
    to_scheduler: Sender<(usize, Report)>,
    turns: Receiver<Turn>,
    aborted: bool,
}

/// The ball that stops a branch (`with_task/2` records its open tasks as
/// evaporated).
fn aborted_ball() -> PrologError {
    PrologError::Thrown(FlatTerm::atomic(Cell::Atom(Atom::new("$par_aborted"))))
}

/// Called by `advance_clock` in a branch: hand the world back and wait for
/// the next turn.
pub fn interleave(m: &mut Machine) -> PResult<()> {
    // A branch's shared world is its engine's world 0.
    let cur = 0;
    let Some(rec) = m.ext::<TimelineState>().running.last_mut() else {
        return Ok(());
    };
    let clock = rec.clock;
    let Some(b) = rec.branch.as_mut() else {
        return Ok(());
    };
    if b.aborted {
        return Err(aborted_ball());
    }
    let (index, tx) = (b.index, b.to_scheduler.clone());
    let world = std::mem::take(&mut m.ext::<WorldState>().worlds[cur]);
    if tx.send((index, Report::Yield(clock, world))).is_err() {
        return Err(aborted_ball());
    }
    let turn = {
        let rec = m.ext::<TimelineState>().running.last_mut();
        match rec.and_then(|r| r.branch.as_mut()) {
            Some(b) => b.turns.recv().unwrap_or(Turn::Abort(clock)),
            None => Turn::Abort(clock),
        }
    };
    match turn {
        Turn::Run(w) => {
            m.ext::<WorldState>().worlds[cur] = w;
            Ok(())
        }
        Turn::Abort(t) => {
            // The branch is stopped at the time the other one failed: its
            // open tasks evaporate then.
            if let Some(r) = m.ext::<TimelineState>().running.last_mut() {
                r.clock = r.clock.min(t);
                if let Some(b) = r.branch.as_mut() {
                    b.aborted = true;
                }
            }
            Err(aborted_ball())
        }
    }
}

/// Where a branch stands, for the scheduler.
#[derive(Clone, Copy, PartialEq)]
enum Stand {
    Waiting(f64),
    Done,
}

/// Run one branch in an engine of its own (on its thread).
fn run_branch(
    db: std::sync::Arc<envision_interpreter::Database>,
    setup: BranchSetup,
    link: Branch,
) {
    let tx = link.to_scheduler.clone();
    let index = link.index;
    let mut m = Machine::new(db);
    *m.ext::<Rng>() = Rng::seeded(setup.seed);
    // Wait for the first turn before anything runs.
    let world = match link.turns.recv() {
        Ok(Turn::Run(w)) => w,
        _ => {
            let _ = tx.send((
                index,
                Report::Done(
                    setup.clock,
                    World::default(),
                    Outcome::Raised(FlatTerm::atomic(Cell::Atom(Atom::new("$par_aborted")))),
                ),
            ));
            return;
        }
    };
    *m.ext::<WorldState>() = WorldState::starting_with(world, setup.flags);
    m.ext::<TimelineState>().preferred = setup.preferred;
    m.ext::<TimelineState>().running.push(Recording {
        timeline: setup.timeline,
        clock: setup.clock,
        tasks: setup.tasks,
        saved_rng: None,
        branch: Some(link),
    });
    let mut vars = Vec::new();
    let g = copy::materialize(&mut m.heap, &setup.goal, &mut vars);
    m.roots.push(g);
    let outcome = match m.solve_once(g) {
        Ok(true) => Outcome::Proved(copy::flat_of(&m.heap, m.roots[0])),
        Ok(false) => Outcome::Failed,
        Err(e) => Outcome::Raised(m.error_ball(&e)),
    };
    m.roots.clear();
    let clock = m
        .ext::<TimelineState>()
        .running
        .last()
        .map_or(setup.clock, |r| r.clock);
    let world = std::mem::take(&mut m.ext::<WorldState>().worlds[0]);
    let _ = tx.send((index, Report::Done(clock, world, outcome)));
}

/// What a branch starts from.
struct BranchSetup {
    goal: FlatTerm,
    seed: u64,
    clock: f64,
    tasks: Vec<usize>,
    timeline: crate::timeline::Shared,
    flags: crate::world::snapshots::PhysicsFlags,
    preferred: Vec<(FlatTerm, FlatTerm)>,
}

/// `'$par'(+Goals)`: run the goals as branches of the running projection
/// (the caller, `par/1`, has opened the par task and checked the goals).
pub fn par(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    m.cur_pred = (Atom::new("par"), 1);
    let goals = type_check::list_items(&m.heap, args[0])?;
    let Some(rec) = m.ext::<TimelineState>().running.last() else {
        // Outside a projection the caller runs them in sequence.
        return Ok(false);
    };
    let (timeline, clock, tasks) = (rec.timeline.clone(), rec.clock, rec.tasks.clone());
    let preferred = m.ext::<TimelineState>().preferred.clone();
    let flags = m.ext::<WorldState>().flags.clone();
    let cur = m.ext::<WorldState>().current;
    let before = m.ext::<WorldState>().worlds[cur].clone();
    let mut setups = Vec::with_capacity(goals.len());
    for g in &goals {
        let seed = m.ext::<Rng>().next_u64();
        setups.push(BranchSetup {
            goal: copy::flat_of(&m.heap, *g),
            seed,
            clock,
            tasks: tasks.clone(),
            timeline: timeline.clone(),
            flags: flags.clone(),
            preferred: preferred.clone(),
        });
    }
    let n = setups.len();
    let db = m.db.clone();
    let mut world = Some(before.clone());
    let mut outcomes: Vec<Option<Outcome>> = (0..n).map(|_| None).collect();
    let mut end_clock = clock;
    std::thread::scope(|s| {
        let (tx, rx) = channel::<(usize, Report)>();
        let mut turns = Vec::with_capacity(n);
        for (i, setup) in setups.into_iter().enumerate() {
            let (ttx, trx) = channel::<Turn>();
            turns.push(ttx);
            let link = Branch {
                index: i,
                to_scheduler: tx.clone(),
                turns: trx,
                aborted: false,
            };
            let db = db.clone();
            let panicked = tx.clone();
            s.spawn(move || {
                let r = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| {
                    run_branch(db, setup, link)
                }));
                if r.is_err() {
                    let ball = FlatTerm::atomic(Cell::Atom(Atom::new("par_branch_panicked")));
                    let _ = panicked.send((
                        i,
                        Report::Done(clock, World::default(), Outcome::Raised(ball)),
                    ));
                }
            });
        }
        drop(tx);
        let mut stand = vec![Stand::Waiting(clock); n];
        let mut stopping: Option<f64> = None;
        loop {
            // The waiting branch with the smallest clock, ties by order.
            let next = (0..n)
                .filter_map(|i| match stand[i] {
                    Stand::Waiting(t) => Some((t, i)),
                    Stand::Done => None,
                })
                .min_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
            let Some((_, i)) = next else { break };
            let turn = if let Some(t) = stopping {
                Turn::Abort(t)
            } else {
                Turn::Run(world.take().unwrap_or_default())
            };
            if turns[i].send(turn).is_err() {
                stand[i] = Stand::Done;
                outcomes[i] = Some(Outcome::Raised(FlatTerm::atomic(Cell::Atom(Atom::new(
                    "$par_aborted",
                )))));
                continue;
            }
            match rx.recv() {
                Ok((j, Report::Yield(t, w))) => {
                    stand[j] = Stand::Waiting(t);
                    if stopping.is_none() {
                        end_clock = end_clock.max(t);
                        world = Some(w);
                    }
                }
                Ok((j, Report::Done(t, w, o))) => {
                    stand[j] = Stand::Done;
                    if stopping.is_none() {
                        world = Some(w);
                        if matches!(o, Outcome::Proved(_)) {
                            end_clock = end_clock.max(t);
                        } else {
                            // The par ends when its first branch fails.
                            stopping = Some(t);
                            end_clock = t;
                        }
                    }
                    outcomes[j] = Some(o);
                }
                Err(_) => break,
            }
        }
    });
    // The parent goes on with the shared world and the latest clock; the
    // world before par comes back on backtracking.
    let cur = m.ext::<WorldState>().current;
    if let Some(w) = world {
        m.ext::<WorldState>().worlds[cur] = w;
    }
    m.push_undo(Box::new(move |m: &mut Machine| {
        if let Some(slot) = m.ext::<WorldState>().worlds.get_mut(cur) {
            *slot = before;
        }
    }));
    if let Some(rec) = m.ext::<TimelineState>().running.last_mut() {
        rec.clock = end_clock;
    }
    // The first error by branch order, else any failure, else the bindings.
    let mut failed = false;
    for o in &outcomes {
        match o {
            Some(Outcome::Raised(b)) if !is_abort(b) => return Err(PrologError::Thrown(b.clone())),
            Some(Outcome::Proved(_)) => {}
            _ => failed = true,
        }
    }
    if failed {
        return Ok(false);
    }
    for (g, o) in goals.iter().zip(outcomes) {
        if let Some(Outcome::Proved(t)) = o {
            let mut vars = Vec::new();
            let c = copy::materialize(&mut m.heap, &t, &mut vars);
            if !m.unify(*g, c) {
                return Ok(false);
            }
        }
    }
    Ok(true)
}

fn is_abort(b: &FlatTerm) -> bool {
    matches!(b.root(), Cell::Atom(a) if a.name() == "$par_aborted")
}
