//! `writeq` output reads back as the same term under the operator table in
//! force, with and without the `iso` flag: random terms over random operator
//! tables. Everything random comes from the engine's seeded generator
//! (`library::arith::Rng`), so a failure names its seed and round and
//! reproduces exactly.
//!
//! The tables are the default one plus a few operators of random names,
//! types and priorities, kept to what `op/3` allows under ISO (no infix and
//! postfix operator of one name; `,`, `|`, `[]` and `{}` untouched). The
//! terms mix atoms that are operators, numbers of both signs, variables,
//! strings, lists, curly terms and compounds whose functors are operators of
//! every class.

use envision_interpreter::library::arith::Rng;
use envision_interpreter::reader::{OpClass, OpTable, OpType, Quotes, ReadFlags, Reader};
use envision_interpreter::term::write::{write_term, WriteOptions};
use envision_interpreter::term::{atoms, Atom, Cell, FlatTerm};
use std::sync::Arc;

/// Names the random operators take: symbol-char, letter-digit and solo
/// names, some of them already operators in the default table.
const OP_NAMES: &[&str] = &[
    "++", "~", "#", "&", "**", "fy", "yf", "xf", "p", "op", "$", "@@", "-", "+", "\\", "^", "?",
    "-->", "dynamic", "is", "=", "e", "f",
];

/// Atoms a term may hold beyond the operator names.
const ATOMS: &[&str] = &[
    "a", "b", "[]", "{}", "!", ";", "'", "A b", "", "\\", ".", "/*", "é", "|", ",",
];

fn pick<'a>(rng: &mut Rng, items: &[&'a str]) -> &'a str {
    items[rng.below(items.len() as u64) as usize]
}

/// The default table with up to eleven random operators added.
fn random_ops(rng: &mut Rng) -> OpTable {
    let mut ops = OpTable::with_defaults();
    for _ in 0..rng.below(12) {
        let name = Atom::new(pick(rng, OP_NAMES));
        let typ = OpType::ALL[rng.below(7) as usize];
        // ISO: no infix and postfix operator of the same name.
        if (typ.class() == OpClass::Infix && ops.postfix(name).is_some())
            || (typ.class() == OpClass::Postfix && ops.infix(name).is_some())
        {
            continue;
        }
        let prio = [1, 9, 100, 200, 500, 700, 999, 1000, 1100, 1200][rng.below(10) as usize];
        ops.add(prio, typ, name);
    }
    ops
}

/// Builds a random term into a flat term, with an explicit work list.
struct Gen<'a> {
    rng: &'a mut Rng,
    ops: &'a OpTable,
    ft: FlatTerm,
}

impl Gen<'_> {
    fn atomic(&mut self) -> Cell {
        match self.rng.below(8) {
            0 | 1 => Cell::Atom(Atom::new(pick(self.rng, OP_NAMES))),
            2 => Cell::Atom(Atom::new(pick(self.rng, ATOMS))),
            3 => Cell::Int(self.rng.below(5) as i64 - 2),
            4 => Cell::Flt([0.5, -1.5, 1.0e10, -0.0][self.rng.below(4) as usize]),
            5 => {
                let v = self.rng.below(3) as u32;
                self.ft.nvars = self.ft.nvars.max(v + 1);
                Cell::Ref(v)
            }
            6 => {
                self.ft.strs.push(Arc::from("s\"t"));
                Cell::Str(self.ft.strs.len() as u32 - 1)
            }
            _ => Cell::Int(i64::from(self.rng.below(1000) as u32)),
        }
    }

    /// A compound whose functor is an operator name (or `f`, `'$VAR'`, `{}`,
    /// `'.'`) with 1 or 2 arguments already built.
    fn compound(&mut self, args: &[Cell]) -> Cell {
        let name = match self.rng.below(10) {
            0 => "$VAR",
            1 => "{}",
            2 => "f",
            3 if args.len() == 2 => ".",
            _ => pick(self.rng, OP_NAMES),
        };
        let _ = self.ops;
        let at = self.ft.cells.len() as u32;
        if name == "." {
            self.ft.cells.extend_from_slice(args);
            return Cell::Lst(at);
        }
        self.ft
            .cells
            .push(Cell::Fun(Atom::new(name), args.len() as u32));
        self.ft.cells.extend_from_slice(args);
        Cell::Cmp(at)
    }

    /// A term of about `size` nodes, built bottom-up from a stack of
    /// finished subterms (no recursion); what is left at the end is joined
    /// by binary compounds, or by a list one time in four.
    fn term(&mut self, size: usize) -> Cell {
        let mut done: Vec<Cell> = Vec::new();
        for _ in 0..size {
            let r = self.rng.below(10);
            if done.len() >= 2 && r < 5 {
                let b = done.pop().unwrap_or(Cell::Atom(atoms::NIL));
                let a = done.pop().unwrap_or(Cell::Atom(atoms::NIL));
                let c = self.compound(&[a, b]);
                done.push(c);
            } else if !done.is_empty() && r < 8 {
                let a = done.pop().unwrap_or(Cell::Atom(atoms::NIL));
                let c = self.compound(&[a]);
                done.push(c);
            } else {
                let c = self.atomic();
                done.push(c);
            }
        }
        let as_list = self.rng.below(4) == 0;
        let mut t = done.pop().unwrap_or(Cell::Atom(atoms::NIL));
        if as_list {
            let at = self.ft.cells.len() as u32;
            self.ft.cells.push(t);
            self.ft.cells.push(Cell::Atom(atoms::NIL));
            t = Cell::Lst(at);
        }
        while let Some(h) = done.pop() {
            t = if as_list {
                let at = self.ft.cells.len() as u32;
                self.ft.cells.push(h);
                self.ft.cells.push(t);
                Cell::Lst(at)
            } else {
                self.compound(&[h, t])
            };
        }
        t
    }
}

/// Write `t` with `writeq` (the `iso` flag as given), read it back with the
/// same flag and table; `Err` says how it went wrong.
fn roundtrip(t: &FlatTerm, ops: &OpTable, iso: bool) -> Result<(), String> {
    let opts = WriteOptions {
        iso,
        ..WriteOptions::writeq()
    };
    let mut text = String::new();
    write_term(t, t.root(), &opts, ops, &mut text);
    let flags = ReadFlags {
        double_quotes: Quotes::String,
        iso,
        ..ReadFlags::default()
    };
    let src = format!("{text} .");
    match Reader::new(&src).next_term(ops, &flags) {
        Ok(Some(rt)) if t.is_variant(&rt.term) => Ok(()),
        Ok(Some(rt)) => {
            let mut back = String::new();
            write_term(&rt.term, rt.term.root(), &opts, ops, &mut back);
            Err(format!("{text:?} read back as {back:?}"))
        }
        other => Err(format!("{text:?} does not read back: {other:?}")),
    }
}

fn run(seed: u64, rounds: usize, iso: bool) -> Vec<String> {
    let mut rng = Rng::seeded(seed);
    let mut failures = Vec::new();
    for round in 0..rounds {
        let ops = random_ops(&mut rng);
        let size = 1 + rng.below(12) as usize;
        let mut g = Gen {
            rng: &mut rng,
            ops: &ops,
            ft: FlatTerm {
                cells: vec![Cell::Atom(atoms::NIL)],
                ..Default::default()
            },
        };
        let root = g.term(size);
        let mut ft = g.ft;
        ft.cells[0] = root;
        // `'$VAR'(N)` prints as a variable name: not the same term.
        if has_numbervar(&ft) {
            continue;
        }
        if let Err(e) = roundtrip(&ft, &ops, iso) {
            let mine: Vec<String> = ops
                .all()
                .into_iter()
                .filter(|(_, _, a)| OP_NAMES.contains(&a.name()))
                .map(|(p, t, a)| format!("op({p},{},{:?})", t.name(), a.name()))
                .collect();
            failures.push(format!(
                "seed {seed} round {round} iso={iso}: {e} with {mine:?}"
            ));
        }
    }
    failures
}

/// Does `t` hold a `'$VAR'(N)` that `writeq` writes as a variable name?
fn has_numbervar(t: &FlatTerm) -> bool {
    t.cells.windows(2).any(|w| {
        matches!(w[0], Cell::Fun(f, 1) if f.name() == "$VAR")
            && matches!(w[1], Cell::Int(_) | Cell::Atom(_))
    })
}

#[test]
fn writeq_reads_back_over_random_operator_tables_default() {
    let failures = run(20261219, 20000, false);
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures[..failures.len().min(15)].join("\n")
    );
}

#[test]
fn writeq_reads_back_over_random_operator_tables_iso() {
    let failures = run(7, 20000, true);
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures[..failures.len().min(15)].join("\n")
    );
}
