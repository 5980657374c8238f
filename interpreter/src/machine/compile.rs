//! Clauses compiled for the solver.
//!
//! A clause becomes a *template*, a flat array of cells in which `Ref(n)` is
//! the clause's n-th variable, plus a body of [`Instr`]uctions. Control
//! constructs (`,` `;` `->` `*->` `\+` `!`) are compiled into jumps and
//! choicepoint marks rather than interpreted as terms, so the solver never
//! builds a goal term for a clause body and never recurses in Rust: a call is
//! "build the arguments from the template into registers, run the callee".
//! The same compiler serves consulted clauses, `assert/1` and the meta-call
//! (`call/1` compiles its goal into a temporary clause whose variables are the
//! goal's own variables).

use super::copy::{copy_atomic, push_block};
use super::database::{Database, Predicate};
use super::error::{Culprit, PResult, PrologError};
use crate::term::{atoms, Atom, Cell, FlatTerm, Store};
use num_bigint::BigInt;
use rustc_hash::FxHashMap;
use std::sync::atomic::AtomicBool;
use std::sync::Arc;

/// First-argument index key of a clause or a call.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Key {
    /// Unbound (a clause with a variable first argument matches any call).
    Any,
    /// An atom.
    Atom(Atom),
    /// A small integer.
    Int(i64),
    /// A float, by bits.
    Flt(u64),
    /// A compound name/arity (lists are `'.'/2`).
    Fun(Atom, u32),
    /// A big integer, by a hash of its value (equal hashes are candidates,
    /// head unification decides).
    Big(u64),
    /// A string, by a hash of its text.
    Str(u64),
    /// Anything else (not indexed further).
    Other,
}

impl Key {
    /// Could a clause with key `self` match a call with key `call`?
    #[inline]
    pub fn matches(self, call: Key) -> bool {
        match (self, call) {
            (Key::Any, _) | (_, Key::Any) => true,
            (a, b) => a == b,
        }
    }

    /// The key of a big integer.
    #[cold]
    pub fn of_big(b: &BigInt) -> Key {
        Key::Big(hash_of(b))
    }

    /// The key of a string.
    #[cold]
    pub fn of_str(s: &str) -> Key {
        Key::Str(hash_of(s))
    }

    /// The key of a dereferenced cell of `store`.
    #[inline(always)]
    pub fn of<S: Store>(store: &S, c: Cell) -> Key {
        match c {
            Cell::Ref(_) => Key::Any,
            Cell::Atom(a) => Key::Atom(a),
            Cell::Int(i) => Key::Int(i),
            Cell::Flt(f) => Key::Flt(f.to_bits()),
            Cell::Lst(_) => Key::Fun(atoms::DOT, 2),
            Cell::Cmp(a) => match store.cell(a) {
                Cell::Fun(f, n) => Key::Fun(f, n),
                _ => Key::Other,
            },
            Cell::Big(i) => Key::of_big(store.big(i)),
            Cell::Str(i) => Key::of_str(store.string(i)),
            Cell::Fun(..) => Key::Other,
        }
    }
}

impl Key {
    /// The key as one word for the scan of a short clause list: 0 for
    /// `Any` (and `Other`, which so matches every call: the scan is only a
    /// filter, head unification decides); atoms by their number, anything
    /// else by a hash of its value, with the kind in the low three bits.
    /// Two different keys may share a word (two integers, say); a clause
    /// is then tried and its head fails, as it would have without the
    /// filter.
    #[inline(always)]
    pub fn word(self) -> u64 {
        const MIX: u64 = 0x9E37_79B9_7F4A_7C15;
        let h = |x: u64, tag: u64| (x.wrapping_mul(MIX) & !7) | tag;
        match self {
            Key::Any | Key::Other => 0,
            Key::Atom(a) => ((a.0 as u64) << 3) | 1,
            Key::Int(i) => h(i as u64, 2),
            Key::Flt(b) => h(b, 3),
            Key::Fun(f, n) => h(((f.0 as u64) << 32) | n as u64, 4),
            Key::Big(x) => (x & !7) | 5,
            Key::Str(x) => (x & !7) | 6,
        }
    }

    /// Could a clause of key word `clause` match a call of key word
    /// `call`? (See [`Key::word`].)
    #[inline(always)]
    pub fn words_match(clause: u64, call: u64) -> bool {
        clause == call || clause == 0 || call == 0
    }
}

fn hash_of<T: std::hash::Hash + ?Sized>(v: &T) -> u64 {
    use std::hash::{BuildHasher, BuildHasherDefault};
    BuildHasherDefault::<rustc_hash::FxHasher>::default().hash_one(v)
}

/// One instruction of a clause body. Labels are resolved to body indices.
#[derive(Clone)]
pub enum Instr {
    /// Call a predicate; its arguments are the template cells starting at the
    /// index (as many as the predicate's arity).
    Call(Arc<Predicate>, u32),
    /// Cut to the clause's cut barrier.
    Cut,
    /// Push a choicepoint that resumes at the body index.
    Alt(u32),
    /// Continue at the body index.
    Jump(u32),
    /// Bind hidden variable `n` to the current choicepoint height.
    MarkCp(u32),
    /// Cut back to the height held in hidden variable `n` plus `keep`
    /// (if-then-else and negation commit with `keep` 0; a cut inside their
    /// condition keeps the else branch with `keep` 1, ISO 7.8.8).
    CutTo(u32, u32),
    /// Soft-cut: disable the choicepoint at the height held in variable `n`
    /// (the else branch of `*->`), keeping the condition's own choicepoints.
    SoftCut(u32),
    /// Fail.
    Fail,
    /// Run a builtin in place (see [`Inline`]), its arguments the template
    /// cells from the index. The predicate is kept for the readers of a
    /// body's calls (tabling's dependency scan).
    Inline(Inline, u32, Arc<Predicate>),
}

/// The builtins a clause body runs in place instead of calling: `=/2`,
/// `==/2`, `\==/2` and the type tests of one cell, which can raise no
/// error, and `is/2`, the arithmetic comparisons, `arg/3` and `functor/3`
/// in their common cases (small integers; a bound term), which go to the
/// builtin's call for every other case and so for every error. They are
/// most of the calls in programs that take terms apart (`unify` makes more
/// calls to `=/2` than to its own predicates), none leaves a choicepoint,
/// and no program can redefine them, so the call (registers, the dispatch,
/// the native's frame) is pure overhead. They still count as inferences,
/// as calls do.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Inline {
    /// `=/2`.
    Unify,
    /// `==/2`.
    Same,
    /// `\==/2`.
    NotSame,
    /// `var/1`.
    Var,
    /// `nonvar/1`.
    Nonvar,
    /// `atom/1`.
    Atom,
    /// `number/1`.
    Number,
    /// `integer/1`.
    Integer,
    /// `float/1`.
    Float,
    /// `atomic/1`.
    Atomic,
    /// `compound/1`.
    Compound,
    /// `callable/1`.
    Callable,
    /// `is/2` over small integers.
    Is,
    /// `</2` over small integers.
    Lt,
    /// `>/2` over small integers.
    Gt,
    /// `=</2` over small integers.
    Le,
    /// `>=/2` over small integers.
    Ge,
    /// `=:=/2` over small integers.
    ArEq,
    /// `=\=/2` over small integers.
    ArNe,
    /// `arg/3` with a small integer and a compound.
    Arg,
    /// `functor/3` of a bound term.
    Functor,
}

impl Inline {
    /// Does the inline form answer every case itself? (`=/2`, `==/2`,
    /// `\==/2` and the type tests do; the others leave cases to the
    /// builtin's call.)
    pub fn always_answers(self) -> bool {
        !matches!(
            self,
            Inline::Is
                | Inline::Lt
                | Inline::Gt
                | Inline::Le
                | Inline::Ge
                | Inline::ArEq
                | Inline::ArNe
                | Inline::Arg
                | Inline::Functor
        )
    }

    /// Is it a type test of one cell (`var/1` ... `callable/1`), which
    /// [`Inline::test`] answers?
    #[inline(always)]
    pub fn is_type_test(self) -> bool {
        matches!(
            self,
            Inline::Var
                | Inline::Nonvar
                | Inline::Atom
                | Inline::Number
                | Inline::Integer
                | Inline::Float
                | Inline::Atomic
                | Inline::Compound
                | Inline::Callable
        )
    }

    /// The inline form of a builtin, if it has one.
    pub fn of(name: &str, arity: u32) -> Option<Inline> {
        Some(match (name, arity) {
            ("=", 2) => Inline::Unify,
            ("==", 2) => Inline::Same,
            ("\\==", 2) => Inline::NotSame,
            ("var", 1) => Inline::Var,
            ("nonvar", 1) => Inline::Nonvar,
            ("atom", 1) => Inline::Atom,
            ("number", 1) => Inline::Number,
            ("integer", 1) => Inline::Integer,
            ("float", 1) => Inline::Float,
            ("atomic", 1) => Inline::Atomic,
            ("compound", 1) => Inline::Compound,
            ("callable", 1) => Inline::Callable,
            ("is", 2) => Inline::Is,
            ("<", 2) => Inline::Lt,
            (">", 2) => Inline::Gt,
            ("=<", 2) => Inline::Le,
            (">=", 2) => Inline::Ge,
            ("=:=", 2) => Inline::ArEq,
            ("=\\=", 2) => Inline::ArNe,
            ("arg", 3) => Inline::Arg,
            ("functor", 3) => Inline::Functor,
            _ => return None,
        })
    }

    /// The test of one dereferenced cell (the type tests).
    #[inline(always)]
    pub fn test(self, c: Cell) -> bool {
        match self {
            Inline::Var => matches!(c, Cell::Ref(_)),
            Inline::Nonvar => !matches!(c, Cell::Ref(_)),
            Inline::Atom => matches!(c, Cell::Atom(_)),
            Inline::Number => c.is_number(),
            Inline::Integer => c.is_integer(),
            Inline::Float => matches!(c, Cell::Flt(_)),
            Inline::Atomic => c.is_atomic(),
            Inline::Compound => c.is_compound(),
            Inline::Callable => matches!(c, Cell::Atom(_) | Cell::Cmp(_) | Cell::Lst(_)),
            _ => false,
        }
    }
}

/// How one subterm of a compiled head meets its heap cell (see
/// [`HeadOp`]): the first occurrence of a variable, a later one, a small
/// constant, or anything else as its template (unified or built by the
/// general walk).
#[derive(Clone, Copy, Debug)]
pub enum Sub {
    /// The first occurrence of slot `n`: the slot takes the cell.
    First(u32),
    /// A later occurrence of slot `n`: unify.
    Val(u32),
    /// An atom or a small integer.
    Const(Cell),
    /// Any other template cell (nested compounds, floats, big integers,
    /// strings).
    Tmpl(Cell),
}

/// One step of a compiled head, WAM-style: the head's arguments are matched
/// against the argument registers in order, each by the instruction its
/// shape needs, instead of a walk that asks every template cell what it is
/// at every call. A list or structure argument runs in read mode against a
/// heap term of its shape and in write mode (building it) against an
/// unbound variable.
#[derive(Clone, Copy, Debug)]
pub enum HeadOp {
    /// Argument `a` is the first occurrence of slot `n`.
    First(u32, u32),
    /// Argument `a` is a later occurrence of slot `n`.
    Val(u32, u32),
    /// Argument `a` is an atom or a small integer.
    Const(u32, Cell),
    /// Argument `a` is `[S0|S1]`.
    List(u32, Sub, Sub),
    /// Argument `a` is a structure whose header is the cell, with its
    /// arguments' subterms at `Clause::subs[i..i + arity]`.
    Struct(u32, Cell, u32),
    /// Argument `a` is any other template (floats, big integers, strings).
    Tmpl(u32, Cell),
}

/// How a chain rule (`H :- G.`) builds one argument of its goal from the
/// head's slots, decided when the clause is compiled: whether a variable
/// was set by the head is known then, not tested at every call.
#[derive(Clone, Copy, Debug)]
pub enum Put {
    /// A slot the head set (or an earlier argument made).
    Slot(u32),
    /// The first occurrence of a variable the head does not have: a new
    /// heap variable, kept in the slot for later arguments.
    Fresh(u32),
    /// An atom, a small integer or a float.
    Const(Cell),
    /// A template to build.
    Build(Cell),
}

/// [`Clause::prefix`] of a body that needs a frame.
pub const NO_PREFIX: u32 = u32::MAX;

/// A compiled clause.
pub struct Clause {
    /// Template cells; see the module doc.
    pub cells: Vec<Cell>,
    /// Arity of the head.
    pub arity: u32,
    /// Number of variables, hidden control variables included.
    pub nvars: u32,
    /// The body.
    pub body: Vec<Instr>,
    /// First-argument key.
    pub key: Key,
    /// The key as a word ([`Key::word`]), for the scan of short lists.
    pub kw: u64,
    /// The head, compiled (see [`HeadOp`]).
    pub head_ops: Vec<HeadOp>,
    /// Does `Machine::head_may_match` pass every call? (No argument of the
    /// head is a constant, a list or a structure: `interpret(G, _)`.) The
    /// test is then skipped when a later clause is weighed for a
    /// choicepoint.
    pub matches_any: bool,
    /// The subterms of the head's structure arguments.
    pub subs: Vec<Sub>,
    /// Slots from this one on are reset to unset on entry: variables first
    /// met inside a template the general walk handles, and variables the
    /// head does not have. The head's instructions set every slot below it
    /// before it is read.
    pub reset_from: u32,
    /// The goal's arguments of a chain rule (a body of one call, after
    /// the `prefix`), compiled; empty for any other clause.
    pub chain: Vec<Put>,
    /// How many instructions the body begins with that are inline
    /// builtins, cuts and `fail`: `enter_clause` runs them on the head's
    /// slots before any frame is made. A body that is only those, or those
    /// and then one call, needs no frame at all (`len([_|T], N0, N) :-
    /// N1 is N0 + 1, len(T, N1, N)`, `p(X) :- X > 0, !.`); any other body
    /// gets its frame after them, so that a clause whose guard fails
    /// (`match(L, [Y|R]) :- nonvar(Y), Y = star(X), !, ...` in `browse`)
    /// never makes one. [`NO_PREFIX`] when the body begins otherwise.
    pub prefix: u32,
    /// Big integers of the template.
    pub bigs: Vec<Arc<BigInt>>,
    /// Strings of the template.
    pub strs: Vec<Arc<str>>,
    /// The clause as a term `Head :- Body` (or `Head`), for `clause/2`,
    /// `retract/1` and `listing/1`.
    pub term: FlatTerm,
    /// Set when retracted; a running call that took its snapshot before may
    /// still use it (logical update view).
    pub erased: AtomicBool,
    /// The generation at which it was retracted (`u64::MAX` while alive). A
    /// call made at generation `g` sees the clause iff `died > g`, so a
    /// retracted clause can stay in the clause list (removing it from the
    /// middle of a long list would copy the list) and still be seen by the
    /// calls that started before the retract: the logical update view.
    pub died: std::sync::atomic::AtomicU64,
    /// The bytes this clause adds to [`asserted_bytes`] (0 for a clause
    /// that was consulted, not asserted), given back when it is freed.
    charged: u64,
}

/// The bytes the clauses that programs asserted take, over every database
/// of the process, while those clauses live (a retracted clause lives on
/// while a running call still holds it, logical update view). Atoms and
/// these clauses are the memory a program can grow that is not on an
/// engine's stacks: `assertz/1` past the `stack_limit` flag's bytes is
/// `resource_error(memory)`, as a string past it is.
static ASSERTED_BYTES: std::sync::atomic::AtomicU64 = std::sync::atomic::AtomicU64::new(0);

/// The bytes asserted clauses hold now (see [`ASSERTED_BYTES`]).
pub fn asserted_bytes() -> u64 {
    ASSERTED_BYTES.load(std::sync::atomic::Ordering::Relaxed)
}

impl Drop for Clause {
    fn drop(&mut self) {
        if self.charged > 0 {
            ASSERTED_BYTES.fetch_sub(self.charged, std::sync::atomic::Ordering::Relaxed);
        }
    }
}

impl Clause {
    /// About the bytes the clause takes: its cells (template and term),
    /// instructions, texts and the record itself.
    pub fn size(&self) -> u64 {
        let cell = std::mem::size_of::<Cell>();
        ((self.cells.len() + self.term.cells.len()) * cell
            + self.body.len() * std::mem::size_of::<Instr>()
            + self.head_ops.len() * std::mem::size_of::<HeadOp>()
            + self.subs.len() * std::mem::size_of::<Sub>()
            + self.chain.len() * std::mem::size_of::<Put>()
            + std::mem::size_of::<Clause>()) as u64
            + self.term.side_bytes() * 2
    }

    /// Charge the clause to the asserted bytes unless they would then pass
    /// `limit`: `false` (and nothing charged) when they would.
    pub fn charge_within(&mut self, limit: u64) -> bool {
        use std::sync::atomic::Ordering;
        let size = self.size();
        let ok = ASSERTED_BYTES
            .fetch_update(Ordering::Relaxed, Ordering::Relaxed, |b| {
                b.checked_add(size).filter(|&n| n <= limit)
            })
            .is_ok();
        if ok {
            self.charged = size;
        }
        ok
    }

    /// Template cell `i`, for an index the compiler made: a call's
    /// argument cells and a block's cells lie inside `cells`, so the
    /// solver reads them without a bounds check.
    #[inline(always)]
    pub(crate) fn template_cell(&self, i: u32) -> Cell {
        debug_assert!((i as usize) < self.cells.len());
        // SAFETY: see above; `cells` is never changed after compiling.
        unsafe { *self.cells.get_unchecked(i as usize) }
    }

    /// Is the clause visible to a call made at generation `g`?
    #[inline]
    pub fn alive_at(&self, g: u64) -> bool {
        self.died.load(std::sync::atomic::Ordering::Relaxed) > g
    }
}

/// Where a `!` in the goal being compiled cuts to.
#[derive(Clone, Copy)]
enum CutTarget {
    /// The clause's barrier.
    Clause,
    /// The height held in hidden variable n, plus the second number.
    Var(u32, u32),
}

enum Task {
    Goal(Cell, CutTarget),
    Emit(Instr),
    Label(u32),
}

/// Compiles terms of a store into clause templates.
pub struct Compiler<'a, S: Store> {
    store: &'a S,
    db: &'a Database,
    cells: Vec<Cell>,
    vars: FxHashMap<u32, u32>,
    /// The store's variable cells in slot order (for the meta-call, whose
    /// frame variables are the goal's own variables).
    pub var_cells: Vec<Cell>,
    nvars: u32,
    bigs: Vec<Arc<BigInt>>,
    strs: Vec<Arc<str>>,
    body: Vec<Instr>,
    labels: Vec<u32>,
    /// The meta-call's compiler: a compound argument of a call is passed
    /// as the goal's own term (a slot set to it), not copied, so that a
    /// cyclic argument (`X = f(X), call((p(X) ; q))`) compiles, and a big
    /// one costs nothing.
    by_reference: bool,
}

impl<'a, S: Store> Compiler<'a, S> {
    /// A compiler over `store`.
    pub fn new(store: &'a S, db: &'a Database) -> Self {
        Compiler {
            store,
            db,
            cells: Vec::new(),
            vars: FxHashMap::default(),
            var_cells: Vec::new(),
            nvars: 0,
            bigs: Vec::new(),
            strs: Vec::new(),
            body: Vec::new(),
            labels: Vec::new(),
            by_reference: false,
        }
    }

    fn slot(&mut self, v: u32, cell: Cell) -> Cell {
        if let Some(&n) = self.vars.get(&v) {
            return Cell::Ref(n);
        }
        let n = self.nvars;
        self.nvars += 1;
        self.vars.insert(v, n);
        self.var_cells.push(cell);
        Cell::Ref(n)
    }

    fn hidden_var(&mut self) -> u32 {
        let n = self.nvars;
        self.nvars += 1;
        self.var_cells.push(Cell::Atom(atoms::NIL));
        n
    }

    /// Translate one non-compound cell; compounds are handled by `fill`.
    fn leaf(&mut self, c: Cell) -> Cell {
        match c {
            Cell::Ref(v) => self.slot(v, c),
            other => copy_atomic(self.store, other, &mut self.bigs, &mut self.strs),
        }
    }

    /// Copy the store cells `src..src+n` into template cells at `dst..dst+n`
    /// (already reserved), iteratively.
    fn fill(&mut self, dst: u32, src: u32, n: u32) {
        let mut work: Vec<(u32, Cell)> = Vec::new();
        for k in (0..n).rev() {
            work.push((dst + k, self.store.cell(src + k)));
        }
        while let Some((d, c)) = work.pop() {
            let c = self.store.deref(c);
            let out = match c {
                Cell::Cmp(_) | Cell::Lst(_) => {
                    push_block(self.store, c, &mut self.cells, &mut work)
                }
                other => self.leaf(other),
            };
            self.cells[d as usize] = out;
        }
    }

    /// Template cells for the arguments of the compound at `args` (arity `n`);
    /// returns the index of the first.
    fn args_block(&mut self, args: u32, n: u32) -> u32 {
        let base = self.cells.len() as u32;
        self.cells
            .extend(std::iter::repeat_n(Cell::Atom(atoms::NIL), n as usize));
        if self.by_reference {
            for k in 0..n {
                let c = self.store.deref(self.store.cell(args + k));
                let out = match c {
                    Cell::Cmp(_) | Cell::Lst(_) => {
                        let v = self.hidden_var();
                        self.var_cells[v as usize] = c;
                        Cell::Ref(v)
                    }
                    other => self.leaf(other),
                };
                self.cells[(base + k) as usize] = out;
            }
            return base;
        }
        self.fill(base, args, n);
        base
    }

    /// A template for a single term; returns the template cell.
    pub fn term(&mut self, c: Cell) -> Cell {
        let base = self.cells.len() as u32;
        self.cells.push(Cell::Atom(atoms::NIL));
        // `fill` reads from the store, so route a single cell through a
        // one-cell view: compounds and atoms alike.
        let c = self.store.deref(c);
        let out = match c {
            Cell::Cmp(_) | Cell::Lst(_) => {
                let (f, n, args) = match self.store.functor_of(c) {
                    Some(x) => x,
                    None => return Cell::Atom(atoms::NIL),
                };
                if let Cell::Lst(_) = c {
                    let b = self.args_block(args, 2);
                    Cell::Lst(b)
                } else {
                    let h = self.cells.len() as u32;
                    self.cells.push(Cell::Fun(f, n));
                    let b = self.args_block(args, n);
                    debug_assert_eq!(b, h + 1);
                    Cell::Cmp(h)
                }
            }
            other => self.leaf(other),
        };
        self.cells[base as usize] = out;
        out
    }

    fn new_label(&mut self) -> u32 {
        self.labels.push(u32::MAX);
        self.labels.len() as u32 - 1
    }

    /// Compile a body goal into instructions.
    fn body(&mut self, goal: Cell) -> PResult<()> {
        let mut tasks = vec![Task::Goal(goal, CutTarget::Clause)];
        while let Some(t) = tasks.pop() {
            match t {
                Task::Emit(i) => self.body.push(i),
                Task::Label(l) => self.labels[l as usize] = self.body.len() as u32,
                Task::Goal(g, cut) => self.goal(g, cut, &mut tasks)?,
            }
        }
        // A body of one inline goal runs on the head's slots with no frame
        // (an inline prefix, see `Clause::prefix`). One that may need its
        // builtin's call (`X is Y` over floats) stays a call: a chain rule
        // needs no frame either, and the fallback would make one.
        if let [Instr::Inline(op, base, p)] = self.body.as_slice() {
            if !op.always_answers() {
                self.body = vec![Instr::Call(p.clone(), *base)];
            }
        }
        // Resolve labels.
        for i in self.body.iter_mut() {
            match i {
                Instr::Alt(l) | Instr::Jump(l) => *l = self.labels[*l as usize],
                _ => {}
            }
        }
        Ok(())
    }

    fn goal(&mut self, g: Cell, cut: CutTarget, tasks: &mut Vec<Task>) -> PResult<()> {
        let g = self.store.deref(g);
        let (name, arity, args) = match g {
            Cell::Ref(_) => {
                let t = self.term(g);
                let base = self.cells.len() as u32;
                self.cells.push(t);
                let p = self.db.pred(atoms::CALL, 1);
                self.body.push(Instr::Call(p, base));
                return Ok(());
            }
            Cell::Atom(a) => (a, 0, 0),
            Cell::Cmp(_) | Cell::Lst(_) => match self.store.functor_of(g) {
                Some(x) => x,
                None => return Err(PrologError::type_err("callable", g)),
            },
            _ => {
                return Err(PrologError::Type(
                    atoms::CALLABLE,
                    Culprit::Flat(crate::machine::copy::flat_of(self.store, g)),
                ))
            }
        };
        let arg = |k: u32| self.store.cell(args + k);
        match (name.name(), arity) {
            ("true", 0) => {}
            ("fail", 0) | ("false", 0) => self.body.push(Instr::Fail),
            ("!", 0) => self.body.push(match cut {
                CutTarget::Clause => Instr::Cut,
                CutTarget::Var(v, k) => Instr::CutTo(v, k),
            }),
            (",", 2) => {
                tasks.push(Task::Goal(arg(1), cut));
                tasks.push(Task::Goal(arg(0), cut));
            }
            (":", 2) => tasks.push(Task::Goal(arg(1), cut)),
            (";", 2) | ("|", 2) => {
                let lhs = self.store.deref(arg(0));
                let rhs = arg(1);
                let ite = match self.store.functor_of(lhs) {
                    Some((f, 2, a)) if f == atoms::ARROW || f == atoms::SOFT => {
                        Some((f == atoms::SOFT, self.store.cell(a), self.store.cell(a + 1)))
                    }
                    _ => None,
                };
                let l_else = self.new_label();
                let l_end = self.new_label();
                // An if-then-else first keeps the choicepoint height in a
                // hidden variable: the condition's success cuts back to it,
                // the alternative included (`*->` soft-cuts it instead).
                let ite = ite.map(|(soft, c, t)| (soft, c, t, self.hidden_var()));
                if let Some((.., v)) = ite {
                    self.body.push(Instr::MarkCp(v));
                }
                // Both forms: the alternative runs the else branch, the
                // first branch jumps over it (tasks run last pushed first).
                self.body.push(Instr::Alt(l_else));
                tasks.push(Task::Label(l_end));
                tasks.push(Task::Goal(rhs, cut));
                tasks.push(Task::Label(l_else));
                tasks.push(Task::Emit(Instr::Jump(l_end)));
                match ite {
                    Some((soft, c, t, v)) => {
                        tasks.push(Task::Goal(t, cut));
                        tasks.push(Task::Emit(if soft {
                            Instr::SoftCut(v)
                        } else {
                            Instr::CutTo(v, 0)
                        }));
                        tasks.push(Task::Goal(c, CutTarget::Var(v, 1)));
                    }
                    None => tasks.push(Task::Goal(lhs, cut)),
                }
            }
            ("->", 2) | ("*->", 2) => {
                let v = self.hidden_var();
                self.body.push(Instr::MarkCp(v));
                tasks.push(Task::Goal(arg(1), cut));
                if name == atoms::ARROW {
                    tasks.push(Task::Emit(Instr::CutTo(v, 0)));
                }
                tasks.push(Task::Goal(arg(0), CutTarget::Var(v, 0)));
            }
            ("\\+", 1) => {
                let v = self.hidden_var();
                let l = self.new_label();
                self.body.push(Instr::MarkCp(v));
                self.body.push(Instr::Alt(l));
                tasks.push(Task::Label(l));
                tasks.push(Task::Emit(Instr::Fail));
                tasks.push(Task::Emit(Instr::CutTo(v, 0)));
                tasks.push(Task::Goal(arg(0), CutTarget::Var(v, 1)));
            }
            _ => {
                let p = self.db.pred(name, arity);
                let base = if arity == 0 {
                    0
                } else {
                    self.args_block(args, arity)
                };
                // Only where the library defines the builtin (an engine
                // with the control table alone does not).
                match Inline::of(name.name(), arity) {
                    Some(op) if p.native.get().is_some() => {
                        self.body.push(Instr::Inline(op, base, p))
                    }
                    _ => self.body.push(Instr::Call(p, base)),
                }
            }
        }
        Ok(())
    }

    fn finish(self, head: u32, arity: u32, key: Key, term: FlatTerm) -> (Clause, Vec<Cell>) {
        let (head_ops, subs, reset_from, mut seen) =
            compile_head(&self.cells, head, arity, self.nvars);
        // A body of inline builtins, cuts and `fail`, then one call or
        // nothing.
        let prefix = {
            let plain = |i: &Instr| matches!(i, Instr::Inline(..) | Instr::Cut | Instr::Fail);
            let lead = self.body.iter().take_while(|i| plain(i)).count();
            match self.body.get(lead) {
                // Only plain instructions, or those and one call.
                None => lead as u32,
                Some(Instr::Call(..)) if lead + 1 == self.body.len() => lead as u32,
                // A frame after the plain ones.
                _ if lead > 0 => lead as u32,
                _ => NO_PREFIX,
            }
        };
        if prefix != NO_PREFIX {
            // The prefix's variables are in the slots by the call: an
            // inline builtin that succeeds has read each of its arguments,
            // and so made a variable for one first met there.
            for i in &self.body[..prefix as usize] {
                if let Instr::Inline(_, base, p) = i {
                    for k in 0..p.arity {
                        template_vars(&self.cells, self.cells[(base + k) as usize], |n| {
                            seen[n as usize] = true
                        });
                    }
                }
            }
        }
        let last = match self.body.last() {
            Some(Instr::Call(p, base))
                if prefix != NO_PREFIX && prefix as usize + 1 == self.body.len() =>
            {
                Some((p.arity, *base))
            }
            _ => None,
        };
        let chain = match last {
            Some((arity, base)) => (0..arity)
                .map(|k| {
                    let t = self.cells[(base + k) as usize];
                    match t {
                        Cell::Ref(n) => {
                            if std::mem::replace(&mut seen[n as usize], true) {
                                Put::Slot(n)
                            } else {
                                Put::Fresh(n)
                            }
                        }
                        Cell::Atom(_) | Cell::Int(_) | Cell::Flt(_) => Put::Const(t),
                        _ => {
                            template_vars(&self.cells, t, |n| seen[n as usize] = true);
                            Put::Build(t)
                        }
                    }
                })
                .collect(),
            _ => Vec::new(),
        };
        let matches_any = head_ops
            .iter()
            .all(|op| matches!(op, HeadOp::First(..) | HeadOp::Val(..) | HeadOp::Tmpl(..)));
        (
            Clause {
                matches_any,
                head_ops,
                subs,
                reset_from,
                chain,
                prefix,
                kw: key.word(),
                cells: self.cells,
                arity,
                nvars: self.nvars,
                body: self.body,
                key,
                bigs: self.bigs,
                strs: self.strs,
                term,
                erased: AtomicBool::new(false),
                died: std::sync::atomic::AtomicU64::new(u64::MAX),
                charged: 0,
            },
            self.var_cells,
        )
    }
}

/// The slots of the variables of template `t`, each given to `f`.
fn template_vars(cells: &[Cell], t: Cell, mut f: impl FnMut(u32)) {
    let mut work = vec![t];
    while let Some(c) = work.pop() {
        match c {
            Cell::Ref(n) => f(n),
            Cell::Lst(i) => {
                work.push(cells[i as usize]);
                work.push(cells[i as usize + 1]);
            }
            Cell::Cmp(i) => {
                if let Cell::Fun(_, n) = cells[i as usize] {
                    for k in 1..=n {
                        work.push(cells[(i + k) as usize]);
                    }
                }
            }
            _ => {}
        }
    }
}

/// Compile the head whose argument cells are `cells[head..head + arity]`
/// into instructions. Also returns the slot from which the clause's slots
/// must be reset on entry (see [`Clause::reset_from`]) and which slots the
/// head sets.
#[allow(clippy::type_complexity)]
fn compile_head(
    cells: &[Cell],
    head: u32,
    arity: u32,
    nvars: u32,
) -> (Vec<HeadOp>, Vec<Sub>, u32, Vec<bool>) {
    let mut seen = vec![false; nvars as usize];
    let mut reset_from = nvars;
    let mut ops = Vec::with_capacity(arity as usize);
    let mut subs = Vec::new();
    // A template's variables are met by the general walk, which tells a
    // first occurrence by the unset marker.
    let template = |t: Cell, seen: &mut Vec<bool>, reset_from: &mut u32| {
        template_vars(cells, t, |n| {
            if !seen[n as usize] {
                seen[n as usize] = true;
                *reset_from = (*reset_from).min(n);
            }
        })
    };
    let sub = |t: Cell, seen: &mut Vec<bool>, reset_from: &mut u32| match t {
        Cell::Ref(n) => {
            if seen[n as usize] {
                Sub::Val(n)
            } else {
                seen[n as usize] = true;
                Sub::First(n)
            }
        }
        Cell::Atom(_) | Cell::Int(_) => Sub::Const(t),
        _ => {
            template(t, seen, reset_from);
            Sub::Tmpl(t)
        }
    };
    for a in 0..arity {
        let t = cells[(head + a) as usize];
        let op = match t {
            Cell::Ref(n) => {
                if seen[n as usize] {
                    HeadOp::Val(a, n)
                } else {
                    seen[n as usize] = true;
                    HeadOp::First(a, n)
                }
            }
            Cell::Atom(_) | Cell::Int(_) => HeadOp::Const(a, t),
            Cell::Lst(i) => {
                let s0 = sub(cells[i as usize], &mut seen, &mut reset_from);
                let s1 = sub(cells[i as usize + 1], &mut seen, &mut reset_from);
                HeadOp::List(a, s0, s1)
            }
            Cell::Cmp(i) => {
                let f = cells[i as usize];
                let n = match f {
                    Cell::Fun(_, n) => n,
                    _ => 0,
                };
                let at = subs.len() as u32;
                for k in 1..=n {
                    let s = sub(cells[(i + k) as usize], &mut seen, &mut reset_from);
                    subs.push(s);
                }
                HeadOp::Struct(a, f, at)
            }
            _ => {
                template(t, &mut seen, &mut reset_from);
                HeadOp::Tmpl(a, t)
            }
        };
        ops.push(op);
    }
    if let Some(n) = seen.iter().position(|s| !s) {
        reset_from = reset_from.min(n as u32);
    }
    (ops, subs, reset_from, seen)
}

/// Split a clause term into head and body, checking the head (ISO 7.5.1).
pub fn split_clause<S: Store>(store: &S, t: Cell) -> PResult<(Cell, Cell)> {
    let t = store.deref(t);
    if let Some((f, 2, a)) = store.functor_of(t) {
        if f == atoms::NECK {
            return Ok((store.deref(store.cell(a)), store.cell(a + 1)));
        }
    }
    Ok((t, Cell::Atom(atoms::TRUE)))
}

/// Compile the clause term `t` of `store` (`Head :- Body` or `Head`).
pub fn compile_clause<S: Store>(store: &S, db: &Database, t: Cell) -> PResult<(Atom, u32, Clause)> {
    let (head, body) = split_clause(store, t)?;
    let (name, arity, args) = match head {
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        Cell::Atom(a) => (a, 0, 0),
        Cell::Cmp(_) | Cell::Lst(_) => match store.functor_of(head) {
            Some(x) => x,
            None => return Err(PrologError::type_err("callable", head)),
        },
        _ => {
            return Err(PrologError::Type(
                atoms::CALLABLE,
                Culprit::Flat(crate::machine::copy::flat_of(store, head)),
            ))
        }
    };
    if store.deref(body).is_number() {
        return Err(PrologError::Type(
            atoms::CALLABLE,
            Culprit::Flat(crate::machine::copy::flat_of(store, body)),
        ));
    }
    let term = crate::machine::copy::flat_of(store, t);
    let mut c = Compiler::new(store, db);
    let h = if arity > 0 {
        c.args_block(args, arity)
    } else {
        0
    };
    let key = if arity > 0 {
        match c.cells[h as usize] {
            Cell::Ref(_) => Key::Any,
            Cell::Atom(a) => Key::Atom(a),
            Cell::Int(i) => Key::Int(i),
            Cell::Flt(f) => Key::Flt(f.to_bits()),
            Cell::Lst(_) => Key::Fun(atoms::DOT, 2),
            Cell::Cmp(i) => match c.cells[i as usize] {
                Cell::Fun(f, n) => Key::Fun(f, n),
                _ => Key::Other,
            },
            Cell::Big(i) => Key::of_big(&c.bigs[i as usize]),
            Cell::Str(i) => Key::of_str(&c.strs[i as usize]),
            Cell::Fun(..) => Key::Other,
        }
    } else {
        Key::Any
    };
    c.body(body)?;
    let (clause, _) = c.finish(h, arity, key, term);
    Ok((name, arity, clause))
}

/// Compile a goal for the meta-call: a clause with no head whose variables
/// are the goal's variables (returned, in slot order).
pub fn compile_goal<S: Store>(
    store: &S,
    db: &Database,
    goal: Cell,
) -> PResult<(Clause, Vec<Cell>)> {
    let mut c = Compiler::new(store, db);
    c.by_reference = true;
    c.body(goal)?;
    Ok(c.finish(0, 0, Key::Any, FlatTerm::default()))
}
