//! The tabling predicates: `table/1` (the directive), `tnot/1`'s checks,
//! `abolish_all_tables/0`, `abolish_table_subgoals/1`, `current_table/2`,
//! and the `'$tbl_*'` natives that `prelude/tabling.pl` drives the fixpoint
//! with. The tables and the completion algorithm are in
//! `machine/tabling.rs`.
//!
//! `:- table p/2` makes `p/2` one clause, `p(A, B) :- '$tbl_call'(p(A, B),
//! 'p tabled'(A, B), none)`, and the loader renames the heads of the
//! clauses that follow to `'p tabled'/2` (the *worker*), so a call of `p/2`
//! goes through its table and the worker runs only inside an evaluation.

use crate::machine::compile::{compile_clause, Clause, Instr};
use crate::machine::database::{Builtin, Database, NativeFn::Det, NativeFn::NonDet, Predicate};
use crate::machine::error::{Culprit, PResult, PrologError};
use crate::machine::tabling::{worker_name, Decls, Mode, Next, Status, TableSpec, TablingState};
use crate::machine::{copy, unify, Machine};
use crate::term::{atoms, Atom, Cell, Store};
use rustc_hash::FxHashSet;
use std::any::{Any, TypeId};
use std::cmp::Ordering as Ord;
use std::sync::atomic::Ordering;
use std::sync::Arc;

/// The engine's tables, borrowed apart from the heap.
fn tables(ext: &mut rustc_hash::FxHashMap<TypeId, Box<dyn Any>>) -> &mut TablingState {
    ext.entry(TypeId::of::<TablingState>())
        .or_insert_with(|| Box::new(TablingState::default()))
        .downcast_mut::<TablingState>()
        .expect("ext entries are keyed by their type")
}

/// Declare that calls of `name/arity` may not run inside a tabled
/// evaluation, for `reason` (a library's predicates whose answers depend on
/// state that no call variant names, such as the current world).
pub fn refuse_in_tables(db: &Database, table: &[Builtin], reason: &str) {
    let mut d = db.tabling.write().unwrap_or_else(|e| e.into_inner());
    let r = Atom::new(reason);
    for b in table {
        d.refused.insert((Atom::new(b.name), b.arity), r);
    }
}

fn int_arg(m: &Machine, c: Cell) -> PResult<u32> {
    match m.deref(c) {
        Cell::Int(i) if i >= 0 => Ok(i as u32),
        Cell::Ref(_) => Err(PrologError::Instantiation),
        c => Err(PrologError::type_err("integer", c)),
    }
}

fn indicator(name: Atom, arity: u32) -> Culprit {
    Culprit::Indicator(name, arity)
}

// ------------------------------------------------------------ declarations

/// A mode term of `p(_, _, min)`.
fn mode_of(m: &Machine, c: Cell) -> PResult<Option<Mode>> {
    let c = m.deref(c);
    let pi_name = |t: Cell| -> PResult<Atom> {
        let t = m.deref(t);
        match t {
            Cell::Atom(a) => Ok(a),
            _ => match m.heap.functor_of(t) {
                Some((f, 2, a)) if f == atoms::SLASH => match m.deref(m.heap.cell(a)) {
                    Cell::Atom(n) => Ok(n),
                    Cell::Ref(_) => Err(PrologError::Instantiation),
                    o => Err(PrologError::type_err("predicate_indicator", o)),
                },
                _ => Err(PrologError::type_err("predicate_indicator", t)),
            },
        }
    };
    match c {
        Cell::Ref(_) => Ok(None),
        Cell::Atom(a) => match a.name() {
            "index" | "+" => Ok(None),
            "min" => Ok(Some(Mode::Min)),
            "max" => Ok(Some(Mode::Max)),
            "first" | "-" => Ok(Some(Mode::First)),
            "last" => Ok(Some(Mode::Last)),
            _ => Err(PrologError::domain_err("table_mode", c)),
        },
        _ => match m.heap.functor_of(c) {
            Some((f, 1, a)) if f.name() == "lattice" => {
                Ok(Some(Mode::Lattice(pi_name(m.heap.cell(a))?)))
            }
            Some((f, 1, a)) if f.name() == "po" => Ok(Some(Mode::Po(pi_name(m.heap.cell(a))?))),
            _ => Err(PrologError::domain_err("table_mode", c)),
        },
    }
}

/// The options of `Spec as Options`.
fn table_options(
    m: &Machine,
    opts: Cell,
    name: Atom,
    arity: u32,
    spec: &mut TableSpec,
) -> PResult<()> {
    for o in crate::library::args::conjuncts(m, opts) {
        match o {
            Cell::Ref(_) => return Err(PrologError::Instantiation),
            Cell::Atom(a) => match a.name() {
                "incremental" => spec.incremental = true,
                "variant" | "private" | "opaque" | "dynamic" => {}
                "subsumptive" | "shared" | "monotonic" => {
                    // Not done: say so rather than run with other semantics.
                    return Err(PrologError::Permission(
                        Atom::new("table"),
                        Atom::new(&format!("{}_table", a.name())),
                        indicator(name, arity),
                    ));
                }
                _ => return Err(PrologError::domain_err("table_option", o)),
            },
            _ => return Err(PrologError::domain_err("table_option", o)),
        }
    }
    Ok(())
}

/// One predicate of a `table/1` directive: `p/2`, `p//1` or `p(_, _, min)`.
fn table_one(m: &mut Machine, c: Cell, opts: Option<Cell>) -> PResult<()> {
    let c = m.deref(c);
    let (name, arity, moded) = match c {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(a) => (a, 0, None),
        _ => match m.heap.functor_of(c) {
            Some((f, 2, a)) if f == atoms::SLASH || f.name() == "//" => {
                let (n, ar) = (m.deref(m.heap.cell(a)), m.deref(m.heap.cell(a + 1)));
                match (n, ar) {
                    (Cell::Atom(n), Cell::Int(k)) if k >= 0 => {
                        let k = k as u32 + if f == atoms::SLASH { 0 } else { 2 };
                        (n, k, None)
                    }
                    (Cell::Ref(_), _) | (_, Cell::Ref(_)) => {
                        return Err(PrologError::Instantiation)
                    }
                    _ => return Err(PrologError::type_err("predicate_indicator", c)),
                }
            }
            Some((f, n, a)) => {
                let mut moded = None;
                for k in 0..n {
                    if let Some(md) = mode_of(m, m.heap.cell(a + k))? {
                        if moded.is_some() {
                            // One moded argument per predicate.
                            return Err(PrologError::Representation(Atom::new(
                                "one_moded_argument",
                            )));
                        }
                        moded = Some((k, md));
                    }
                }
                (f, n, moded)
            }
            None => return Err(PrologError::type_err("predicate_indicator", c)),
        },
    };
    let p = m.db.pred(name, arity);
    if p.is_builtin() {
        return Err(PrologError::Permission(
            Atom::new("modify"),
            Atom::new("static_procedure"),
            indicator(name, arity),
        ));
    }
    if p.is_dynamic() {
        // Clauses asserted into the wrapper would bypass the table.
        return Err(PrologError::Permission(
            Atom::new("table"),
            Atom::new("dynamic_procedure"),
            indicator(name, arity),
        ));
    }
    let mut spec = TableSpec {
        moded,
        incremental: false,
    };
    if let Some(o) = opts {
        table_options(m, o, name, arity, &mut spec)?;
    }
    // The wrapper: p(A..) :- '$tbl_call'(p(A..), 'p tabled'(W..), Out).
    let args: Vec<Cell> = (0..arity).map(|_| m.heap.new_var()).collect();
    let mut wargs = args.clone();
    let out = match &spec.moded {
        Some((k, _)) => {
            let v = m.heap.new_var();
            wargs[*k as usize] = v;
            v
        }
        None => Cell::Atom(Atom::new("none")),
    };
    let head = m.heap.compound(name, &args);
    let head2 = m.heap.compound(name, &args);
    let worker = m.heap.compound(worker_name(name), &wargs);
    let body = m
        .heap
        .compound(Atom::new("$tbl_call"), &[head2, worker, out]);
    let clause = m.heap.compound(atoms::NECK, &[head, body]);
    let (_, _, cl) = compile_clause(&m.heap, &m.db, clause)?;
    // Clauses loaded before the directive move to the worker.
    let was_tabled = {
        let d = m.db.tabling.read().unwrap_or_else(|e| e.into_inner());
        d.tabled.contains_key(&(name, arity))
    };
    let old: Vec<crate::term::FlatTerm> = if was_tabled {
        Vec::new()
    } else {
        p.clauses
            .load()
            .iter()
            .filter(|c| !c.erased.load(Ordering::Relaxed))
            .map(|c| c.term.clone())
            .collect()
    };
    p.clear();
    p.add_clause(cl, false);
    let w = m.db.pred(worker_name(name), arity);
    w.defined.store(true, Ordering::Relaxed);
    {
        let mut d = m.db.tabling.write().unwrap_or_else(|e| e.into_inner());
        d.tabled.insert((name, arity), spec);
    }
    if !old.is_empty() {
        w.clear();
        let mut moved = Vec::with_capacity(old.len());
        for t in &old {
            let mut v = Vec::new();
            let c = copy::materialize(&mut m.heap, t, &mut v);
            let c = rename_tabled_head(m, c);
            moved.push(compile_clause(&m.heap, &m.db, c)?.2);
        }
        w.add_clauses(moved);
    }
    // A new definition makes old tables wrong.
    tables(&mut m.ext).clear();
    Ok(())
}

/// `table(+Specs)`: the directive `:- table p/2, q(_, min)`.
fn table1(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let mut work = vec![(args[0], None)];
    while let Some((c, opts)) = work.pop() {
        let c = m.deref(c);
        match c {
            Cell::Atom(atoms::NIL) => {}
            Cell::Lst(a) => {
                work.push((m.heap.cell(a + 1), opts));
                work.push((m.heap.cell(a), opts));
            }
            _ => match m.heap.functor_of(c) {
                Some((f, 2, a)) if f == atoms::COMMA => {
                    work.push((m.heap.cell(a + 1), opts));
                    work.push((m.heap.cell(a), opts));
                }
                Some((f, 2, a)) if f.name() == "as" => {
                    work.push((m.heap.cell(a), Some(m.heap.cell(a + 1))));
                }
                _ => table_one(m, c, opts)?,
            },
        }
    }
    Ok(true)
}

/// `Spec as Options` in `dynamic/1`: `:- dynamic p/1 as incremental`.
/// Called by the loader's `declare` with the indicator already declared.
pub fn dynamic_options(m: &mut Machine, name: Atom, arity: u32, opts: Cell) -> PResult<()> {
    for o in crate::library::args::conjuncts(m, opts) {
        match o {
            Cell::Ref(_) => return Err(PrologError::Instantiation),
            Cell::Atom(a) => match a.name() {
                "incremental" => {
                    let mut d = m.db.tabling.write().unwrap_or_else(|e| e.into_inner());
                    d.incremental.insert((name, arity));
                }
                "opaque" | "monotonic" | "private" | "shared" => {}
                _ => return Err(PrologError::domain_err("dynamic_option", o)),
            },
            _ => return Err(PrologError::domain_err("dynamic_option", o)),
        }
    }
    Ok(())
}

/// The moded value a table keeps for the answer in `slot`, built on the heap.
fn stored_value(
    tab: &crate::machine::tabling::Table,
    slot: u32,
    heap: &mut crate::machine::Heap,
) -> Cell {
    let mut vars = Vec::new();
    let mut out = Vec::new();
    tab.values
        .materialize(tab.vals[slot as usize], 1, heap, &mut vars, &mut out);
    out[0]
}

/// What names a call's variant: its name, arity and the arguments from
/// `a` on, less the moded one (`mk`), whose value the table keeps.
fn variant_roots(m: &Machine, name: Atom, arity: u32, a: u32, mk: Option<u32>) -> Vec<Cell> {
    let mut roots = vec![Cell::Atom(name), Cell::Int(arity as i64)];
    roots.extend(
        (0..arity)
            .filter(|&k| Some(k) != mk)
            .map(|k| m.heap.cell(a + k)),
    );
    roots
}

/// The loader's hook: the head of a clause of a tabled predicate is renamed
/// to its worker. Other clauses come back unchanged.
pub fn rename_tabled_head(m: &mut Machine, c: Cell) -> Cell {
    let d = m.db.tabling.read().unwrap_or_else(|e| e.into_inner());
    if d.tabled.is_empty() {
        return c;
    }
    let c = m.deref(c);
    let (head, body) = match m.heap.functor_of(c) {
        Some((f, 2, a)) if f == atoms::NECK => (m.deref(m.heap.cell(a)), Some(m.heap.cell(a + 1))),
        _ => (c, None),
    };
    let (name, arity, a) = match head {
        Cell::Atom(n) => (n, 0, 0),
        _ => match m.heap.functor_of(head) {
            Some(x) => x,
            None => return c,
        },
    };
    if !d.tabled.contains_key(&(name, arity)) {
        return c;
    }
    drop(d);
    let args: Vec<Cell> = (0..arity).map(|k| m.heap.cell(a + k)).collect();
    let h = m.heap.compound(worker_name(name), &args);
    match body {
        Some(b) => m.heap.compound(atoms::NECK, &[h, b]),
        None => h,
    }
}

// ------------------------------------------------------- static dependencies

/// What the clauses a tabled predicate can reach call: the first predicate
/// a library refused for tables, and the incremental dynamic predicates.
struct Reach {
    refused: Option<((Atom, u32), Atom)>,
    incremental: Vec<Arc<Predicate>>,
}

/// Walk the program from `start` over every predicate a clause body names
/// (called, or named as a term, which covers meta-calls such as
/// `findall(X, q(X), L)`), with an explicit work list.
fn reach(db: &Database, decls: &Decls, start: (Atom, u32)) -> Reach {
    let mut out = Reach {
        refused: None,
        incremental: Vec::new(),
    };
    let mut seen: FxHashSet<(Atom, u32)> = FxHashSet::default();
    // Each predicate with the library predicate through which the program
    // reached it (what an error names: `on/2`, not its helpers).
    type Item = ((Atom, u32), Option<(Atom, u32)>);
    let mut work: Vec<Item> = vec![(start, None)];
    seen.insert(start);
    while let Some((key, origin)) = work.pop() {
        if let Some(r) = decls.refused.get(&key) {
            if out.refused.is_none() {
                out.refused = Some((origin.unwrap_or(key), *r));
            }
            continue;
        }
        let Some(p) = db.lookup(key.0, key.1) else {
            continue;
        };
        if decls.incremental.contains(&key) {
            out.incremental.push(p.clone());
        }
        if p.is_native() {
            continue;
        }
        let origin = origin.or_else(|| p.library.load(Ordering::Relaxed).then_some(key));
        let cls = p.clauses.load();
        let mut look = |k: (Atom, u32)| {
            if seen.insert(k) {
                let o =
                    origin.or_else(|| db.lookup(k.0, k.1).filter(|q| q.is_builtin()).map(|_| k));
                work.push((k, o));
            }
        };
        for c in cls.iter() {
            if c.body.is_empty() || c.erased.load(Ordering::Relaxed) {
                continue;
            }
            for i in &c.body {
                if let Instr::Call(q, _) | Instr::Inline(_, _, q) = i {
                    look((q.name, q.arity));
                }
            }
            scan_cells(c, &mut look);
        }
    }
    out
}

fn scan_cells(c: &Clause, f: &mut dyn FnMut((Atom, u32))) {
    for &cell in &c.cells {
        match cell {
            Cell::Fun(n, a) => f((n, a)),
            Cell::Atom(n) => f((n, 0)),
            _ => {}
        }
    }
}

// ------------------------------------------------------------ the natives

/// `'$tbl_variant'(+Goal, -Table, -Status, -Keys)`: the table of Goal's
/// call variant (made if new), what to do with it (`complete`, `consume`,
/// `eval`: an evaluation frame was pushed, undone by backtracking past this
/// call), and `'$k'(V1, ..., Vn)`, Goal's variables outside its moded
/// argument.
fn tbl_variant(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let g = m.deref(args[0]);
    let (name, arity, a) = match g {
        Cell::Atom(n) => (n, 0, 0),
        _ => match m.heap.functor_of(g) {
            Some(x) => x,
            None => return Err(PrologError::type_err("callable", g)),
        },
    };
    let spec = {
        let d = m.db.tabling.read().unwrap_or_else(|e| e.into_inner());
        match d.tabled.get(&(name, arity)) {
            Some(s) => s.clone(),
            None => {
                return Err(PrologError::Existence(
                    Atom::new("table"),
                    indicator(name, arity),
                ))
            }
        }
    };
    let mk = spec.moded.as_ref().map(|(k, _)| *k);
    let roots = variant_roots(m, name, arity, a, mk);
    let st = tables(&mut m.ext);
    st.variants.flatten(&m.heap, &roots)?;
    let vars = st.variants.vars.clone();
    let width = vars.len();
    let heap = &m.heap;
    let (t, fresh) = st.table_for(
        || copy::flat_of(heap, g),
        width,
        spec.moded.clone(),
        (name, arity),
    );
    // A completed incremental table whose dynamic predicates changed is
    // evaluated again.
    let stale = st.tables.get(&t).is_some_and(|tab| {
        tab.status == Status::Complete
            && tab.deps.as_ref().is_some_and(|d| {
                d.iter()
                    .any(|(p, v)| p.version.load(Ordering::Acquire) != *v)
            })
    });
    let (t, fresh) = if stale {
        st.remove_table(t);
        st.variants.flatten(&m.heap, &roots)?;
        let heap = &m.heap;
        st.table_for(
            || copy::flat_of(heap, g),
            width,
            spec.moded.clone(),
            (name, arity),
        )
    } else {
        (t, fresh)
    };
    if fresh {
        // A new table: may its clauses run inside an evaluation?
        let needs = {
            let d = m.db.tabling.read().unwrap_or_else(|e| e.into_inner());
            !d.refused.is_empty() || spec.incremental
        };
        if needs {
            let r = {
                let d = m.db.tabling.read().unwrap_or_else(|e| e.into_inner());
                reach(&m.db, &d, (worker_name(name), arity))
            };
            if let Some(((pn, pa), why)) = r.refused {
                tables(&mut m.ext).remove_table(t);
                m.cur_pred = (name, arity);
                return Err(PrologError::Permission(
                    Atom::new("table"),
                    why,
                    indicator(pn, pa),
                ));
            }
            if spec.incremental {
                let deps = r
                    .incremental
                    .into_iter()
                    .map(|p| {
                        let v = p.version.load(Ordering::Acquire);
                        (p, v)
                    })
                    .collect();
                if let Some(tab) = tables(&mut m.ext).tables.get_mut(&t) {
                    tab.deps = Some(deps);
                }
            }
        }
    }
    let st = tables(&mut m.ext);
    let next = st.next_for(t, fresh);
    if next == Next::Eval {
        if let Some((depth, serial)) = st.top_serial() {
            m.push_undo(Box::new(move |m: &mut Machine| {
                tables(&mut m.ext).abandon(depth, serial)
            }));
        }
    }
    let status = match next {
        Next::Complete => "complete",
        Next::Consume => "consume",
        Next::Eval => "eval",
    };
    let keys = m.heap.compound(Atom::new("$k"), &vars);
    Ok(m.unify(args[1], Cell::Int(t as i64))
        && m.unify(args[2], Cell::Atom(Atom::new(status)))
        && m.unify(args[3], keys))
}

/// The arguments of a `'$k'(...)` term.
fn key_args(m: &Machine, keys: Cell) -> Vec<Cell> {
    let (a, n) = key_range(m, keys);
    (0..n).map(|i| m.heap.cell(a + i)).collect()
}

/// Where the arguments of a `'$k'(...)` term are: (address, count).
fn key_range(m: &Machine, keys: Cell) -> (u32, u32) {
    match m.heap.functor_of(m.deref(keys)) {
        Some((_, n, a)) => (a, n),
        None => (0, 0),
    }
}

/// Unify answer `slot` of table `t` with the key variables (the arguments
/// at `keys`) and the moded argument of the goal.
fn give_answer(m: &mut Machine, t: u32, slot: u32, keys: (u32, u32), goal: Cell) -> bool {
    let st = tables(&mut m.ext);
    let mut roots = std::mem::take(&mut st.roots);
    let mut vars = std::mem::take(&mut st.vscratch);
    vars.clear();
    let Some(tab) = st.tables.get(&t) else {
        return false;
    };
    tab.answers
        .materialize(slot, tab.width, &mut m.heap, &mut vars, &mut roots);
    let moded_val = match &tab.moded {
        Some((k, _)) => {
            let mut vv = Vec::new();
            let mut out = Vec::new();
            let e = tab.vals[slot as usize];
            tab.values.materialize(e, 1, &mut m.heap, &mut vv, &mut out);
            Some((*k, out[0]))
        }
        None => None,
    };
    let mut ok = true;
    for (k, &r) in roots.iter().enumerate() {
        let kv = m.heap.cells[(keys.0 + k as u32) as usize];
        if !m.unify(kv, r) {
            ok = false;
            break;
        }
    }
    let st = tables(&mut m.ext);
    st.roots = roots;
    st.vscratch = vars;
    if !ok {
        return false;
    }
    if let Some((k, v)) = moded_val {
        let g = m.deref(goal);
        if let Some((_, _, a)) = m.heap.functor_of(g) {
            let arg = m.heap.cell(a + k);
            return m.unify(arg, v);
        }
    }
    true
}

/// `'$tbl_answers'(+Table, +Keys, +Goal)`: the answers of the table, on
/// backtracking; for a table still being filled, also those added while
/// this consumer runs. Running out of them is recorded (see
/// `TablingState::exhausted`).
fn tbl_answers(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    let t = int_arg(m, args[0])?;
    let keys = key_range(m, args[1]);
    let mut i = state
        .as_ref()
        .and_then(|s| s.downcast_ref::<usize>())
        .copied()
        .unwrap_or(0);
    loop {
        let (slot, last) = {
            let st = tables(&mut m.ext);
            let Some(tab) = st.tables.get(&t) else {
                *state = None;
                return Ok(false);
            };
            let complete = tab.status == Status::Complete;
            let n = if tab.moded.is_some() && !complete {
                tab.log.len()
            } else {
                tab.answer_count()
            };
            if i >= n {
                st.exhausted(t);
                *state = None;
                return Ok(false);
            }
            let slot = if tab.moded.is_some() && !complete {
                tab.log[i]
            } else {
                i as u32
            };
            (slot, complete && i + 1 == n)
        };
        i += 1;
        // A bound argument of the goal may not match: undo and go on.
        let goal = args[2];
        if m.tentative(|m| {
            let ok = give_answer(m, t, slot, keys, goal);
            (ok, ok)
        }) {
            if last {
                *state = None;
            } else if let Some(b) = state.as_mut().and_then(|s| s.downcast_mut::<usize>()) {
                *b = i;
            } else {
                *state = Some(Box::new(i));
            }
            return Ok(true);
        }
    }
}

/// `'$tbl_add'(+Table, +Keys, +Out, -Old)`: add the answer Keys (with
/// moded value Out). Fails when that is all there is to do; succeeds with
/// the old value when a `lattice` or `po` mode must decide in Prolog.
fn tbl_add(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let t = int_arg(m, args[0])?;
    let (ka, kn) = key_range(m, args[1]);
    let st = tables(&mut m.ext);
    let Some(tab) = st.tables.get_mut(&t) else {
        return Ok(false);
    };
    let keys = &m.heap.cells[ka as usize..(ka + kn) as usize];
    tab.answers.flatten(&m.heap, keys)?;
    let Some((_, mode)) = tab.moded.clone() else {
        tab.answers.insert();
        return Ok(false);
    };
    let (slot, new) = tab.answers.insert();
    if new {
        tab.values.flatten(&m.heap, &[args[2]])?;
        let e = tab.values.push_unindexed();
        tab.vals.push(e);
        tab.log.push(slot);
        return Ok(false);
    }
    let old = stored_value(tab, slot, &mut m.heap);
    let replace = match mode {
        Mode::First => false,
        Mode::Last => !variant(m, old, args[2]),
        Mode::Min => unify::compare(&m.heap, args[2], old) == Ord::Less,
        Mode::Max => unify::compare(&m.heap, args[2], old) == Ord::Greater,
        Mode::Lattice(_) | Mode::Po(_) => return Ok(m.unify(args[3], old)),
    };
    if replace {
        set_value(m, t, slot, args[2])?;
    }
    Ok(false)
}

/// Are two heap terms variants of each other?
fn variant(m: &Machine, a: Cell, b: Cell) -> bool {
    let mut s = crate::machine::tabling::TermSet::default();
    if s.flatten(&m.heap, &[a]).is_err() {
        return false;
    }
    s.insert();
    s.flatten(&m.heap, &[b]).is_ok() && s.find().is_some()
}

fn set_value(m: &mut Machine, t: u32, slot: u32, v: Cell) -> PResult<()> {
    let st = tables(&mut m.ext);
    if let Some(tab) = st.tables.get_mut(&t) {
        tab.values.flatten(&m.heap, &[v])?;
        let e = tab.values.push_unindexed();
        tab.vals[slot as usize] = e;
        tab.log.push(slot);
    }
    Ok(())
}

/// `'$tbl_update'(+Table, +Keys, +New)`: the joined value of a `lattice`
/// or `po` answer; a change only if it is not a variant of the old one.
fn tbl_update(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let t = int_arg(m, args[0])?;
    let keys = key_args(m, args[1]);
    let st = tables(&mut m.ext);
    let Some(tab) = st.tables.get_mut(&t) else {
        return Ok(false);
    };
    tab.answers.flatten(&m.heap, &keys)?;
    let Some(slot) = tab.answers.find() else {
        return Ok(false);
    };
    let old = stored_value(tab, slot, &mut m.heap);
    if !variant(m, old, args[2]) {
        set_value(m, t, slot, args[2])?;
    }
    Ok(false)
}

/// `'$tbl_mode'(+Table, -Mode)`: `lattice(P)` or `po(P)` (for the join).
fn tbl_mode(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let t = int_arg(m, args[0])?;
    let mode = tables(&mut m.ext)
        .tables
        .get(&t)
        .and_then(|tab| tab.moded.clone());
    let c = match mode {
        Some((_, Mode::Lattice(p))) => m.heap.compound(Atom::new("lattice"), &[Cell::Atom(p)]),
        Some((_, Mode::Po(p))) => m.heap.compound(Atom::new("po"), &[Cell::Atom(p)]),
        _ => return Ok(false),
    };
    Ok(m.unify(args[1], c))
}

/// `'$tbl_round_end'(+Table)`: fails when another round is needed;
/// succeeds when the evaluation is over (complete, or incomplete until its
/// leader completes).
fn tbl_round_end(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let t = int_arg(m, args[0])?;
    let (done, completed) = tables(&mut m.ext).round_end(t)?;
    if !done {
        return Ok(false);
    }
    // Completed incremental tables remember the versions they saw.
    for id in completed {
        let st = tables(&mut m.ext);
        if let Some(tab) = st.tables.get_mut(&id) {
            if let Some(d) = &mut tab.deps {
                for (p, v) in d.iter_mut() {
                    *v = p.version.load(Ordering::Acquire);
                }
            }
        }
    }
    Ok(true)
}

/// The tabled goal of `tnot/1` (or an error naming it).
fn tabled_goal(m: &Machine, g: Cell) -> PResult<(Atom, u32)> {
    let g = m.deref(g);
    let (name, arity) = match g {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(n) => (n, 0),
        _ => match m.heap.functor_of(g) {
            Some((n, a, _)) => (n, a),
            None => return Err(PrologError::type_err("callable", g)),
        },
    };
    let d = m.db.tabling.read().unwrap_or_else(|e| e.into_inner());
    if !d.tabled.contains_key(&(name, arity)) {
        return Err(PrologError::Permission(
            Atom::new("tnot"),
            Atom::new("non_tabled_procedure"),
            indicator(name, arity),
        ));
    }
    Ok((name, arity))
}

/// The status of Goal's variant table, if it has one.
fn variant_status(m: &mut Machine, g: Cell) -> PResult<Option<Status>> {
    let g = m.deref(g);
    let (name, arity, a) = match g {
        Cell::Atom(n) => (n, 0, 0),
        _ => match m.heap.functor_of(g) {
            Some(x) => x,
            None => return Ok(None),
        },
    };
    let mk = {
        let d = m.db.tabling.read().unwrap_or_else(|e| e.into_inner());
        d.tabled
            .get(&(name, arity))
            .and_then(|s| s.moded.as_ref().map(|(k, _)| *k))
    };
    let roots = variant_roots(m, name, arity, a, mk);
    let st = tables(&mut m.ext);
    st.variants.flatten(&m.heap, &roots)?;
    let Some(e) = st.variants.find() else {
        return Ok(None);
    };
    Ok(st
        .tables
        .values()
        .find(|tab| tab.variant == e)
        .map(|tab| tab.status))
}

/// `'$tbl_tnot_check'(+Goal, +When)`: `tnot/1`'s guard. Goal must be
/// tabled; its table may not be in evaluation (before) and must be
/// complete (after): otherwise the negation is inside the component it
/// negates, and the program is not stratified.
fn tbl_tnot_check(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    m.cur_pred = (Atom::new("tnot"), 1);
    tabled_goal(m, args[0])?;
    let after = matches!(m.deref(args[1]), Cell::Atom(a) if a.name() == "after");
    let s = variant_status(m, args[0])?;
    let ok = match s {
        Some(Status::Complete) => true,
        None => !after,
        Some(_) => false,
    };
    if ok {
        return Ok(true);
    }
    Err(PrologError::Permission(
        Atom::new("tnot"),
        Atom::new("non_stratified_program"),
        Culprit::Flat(copy::flat_of(&m.heap, args[0])),
    ))
}

/// `abolish_all_tables`: forget every table of this engine.
fn abolish_all_tables(m: &mut Machine, _args: &[Cell]) -> PResult<bool> {
    let st = tables(&mut m.ext);
    if st.evaluating() {
        return Err(PrologError::Permission(
            Atom::new("abolish"),
            Atom::new("incomplete_table"),
            Culprit::Atom(Atom::new("abolish_all_tables")),
        ));
    }
    st.clear();
    Ok(true)
}

/// `abolish_table_subgoals(:Goal)`: forget the tables of the call variants
/// that unify with Goal.
fn abolish_table_subgoals(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let g = m.deref(args[0]);
    match g {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(_) | Cell::Cmp(_) => {}
        _ => return Err(PrologError::type_err("callable", g)),
    }
    let list: Vec<(u32, crate::term::FlatTerm, Status)> = tables(&mut m.ext)
        .tables
        .iter()
        .map(|(&id, tab)| (id, tab.goal.clone(), tab.status))
        .collect();
    let mut doomed = Vec::new();
    for (id, goal, status) in list {
        let ok = m.tentative(|m| {
            let mut v = Vec::new();
            let c = copy::materialize(&mut m.heap, &goal, &mut v);
            (false, m.unify(g, c))
        });
        if ok {
            if status != Status::Complete {
                return Err(PrologError::Permission(
                    Atom::new("abolish"),
                    Atom::new("incomplete_table"),
                    Culprit::Flat(goal),
                ));
            }
            doomed.push(id);
        }
    }
    let st = tables(&mut m.ext);
    for id in doomed {
        st.remove_table(id);
    }
    Ok(true)
}

/// `'$tbl_tables'(-List)`: `Variant-'$table'(Id)-Status` for every table.
fn tbl_tables(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let mut list: Vec<(u32, crate::term::FlatTerm, Status, usize)> = tables(&mut m.ext)
        .tables
        .iter()
        .map(|(&id, tab)| (id, tab.goal.clone(), tab.status, tab.answer_count()))
        .collect();
    list.sort_by_key(|x| x.0);
    let mut items = Vec::with_capacity(list.len());
    for (id, goal, status, n) in list {
        let mut v = Vec::new();
        let g = copy::materialize(&mut m.heap, &goal, &mut v);
        let h = m
            .heap
            .compound(Atom::new("$table"), &[Cell::Int(id as i64)]);
        let s = match status {
            Status::Complete => "complete",
            _ => "incomplete",
        };
        let item = m.heap.compound(
            Atom::new("t"),
            &[g, h, Cell::Atom(Atom::new(s)), Cell::Int(n as i64)],
        );
        items.push(item);
    }
    let l = m.heap.list(&items);
    Ok(m.unify(args[0], l))
}

/// The tabling predicates.
#[rustfmt::skip]
pub const TABLING: &[Builtin] = &[
    builtin!("table", 1, Det(table1), "+specs", "Declare tabled predicates: p/2, p//1, p(_,_,min) (modes min, max, first, last, lattice(P/3), po(P/2)); Spec as incremental.", false),
    builtin!("abolish_all_tables", 0, Det(abolish_all_tables), "", "Forget every table of this engine (not while an evaluation runs).", false),
    builtin!("abolish_table_subgoals", 1, Det(abolish_table_subgoals), ":goal", "Forget the tables of the call variants that unify with Goal.", false),
    builtin!("$tbl_variant", 4, Det(tbl_variant), "+goal,-table,-status,-keys", "Tabling: the table of a call variant and what to do with it.", false),
    builtin!("$tbl_answers", 3, NonDet(tbl_answers), "+table,+keys,+goal", "Tabling: the answers of a table.", false),
    builtin!("$tbl_add", 4, Det(tbl_add), "+table,+keys,+out,-old", "Tabling: add an answer.", false),
    builtin!("$tbl_update", 3, Det(tbl_update), "+table,+keys,+new", "Tabling: replace a moded answer's value.", false),
    builtin!("$tbl_mode", 2, Det(tbl_mode), "+table,-mode", "Tabling: a table's lattice or po mode.", false),
    builtin!("$tbl_round_end", 1, Det(tbl_round_end), "+table", "Tabling: end a round of an evaluation.", false),
    builtin!("$tbl_tnot_check", 2, Det(tbl_tnot_check), "+goal,+when", "Tabling: tnot/1's stratification guard.", false),
    builtin!("$tbl_tables", 1, Det(tbl_tables), "-list", "Tabling: every table of this engine.", false),
];
