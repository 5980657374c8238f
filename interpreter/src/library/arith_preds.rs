//! The arithmetic predicates (ISO 8.6, 8.7): `is/2` and the comparisons,
//! over the evaluator in `arith.rs`.
//!
//! The common cases of a benchmark's inner loop, `N1 is N - 1`, `N > 0`,
//! `C is X mod 10`, `(H * 31 + 4) mod P`, take a fast path: small integer
//! expressions of the integer operators, a few levels deep, are computed
//! with checked `i64` arithmetic without building a `Num`; everything else
//! (and any overflow) goes to the full evaluator.

use super::arith::{self, ArithCtx, CmpOp, Rng};
use crate::machine::compile::Clause;
use crate::machine::database::{Builtin, NativeFn::Det};
use crate::machine::error::{PResult, PrologError};
use crate::machine::{is_unset, Machine};
use crate::term::{atoms, Atom, Cell, Store};
use std::sync::OnceLock;

/// The engine's evaluation context (random generator, scratch stacks).
fn ctx(m: &mut Machine) -> &mut ArithCtx {
    m.ext::<ArithCtx>()
}

/// The evaluation context with the engine's one generator moved into it
/// (so that `random/1` draws from the same sequence as `random_between/3`
/// and the world's sampling).
fn with_engine_rng(m: &mut Machine) -> ArithCtx {
    let mut c = std::mem::take(ctx(m));
    std::mem::swap(&mut c.rng, m.ext::<Rng>());
    if c.interrupt.is_none() {
        c.interrupt = Some(m.interrupt.clone());
    }
    c.deadline = m.deadline();
    c.stopped = None;
    c
}

/// What the engine raises for an evaluation that stopped early (see
/// `ArithCtx::interrupt`): Ctrl-C's abort, or the exceeded time limit, as
/// the next call would have raised them.
pub(crate) fn stopped(m: &mut Machine, s: arith::Stop) -> PrologError {
    match s {
        arith::Stop::Interrupt => {
            m.interrupt
                .store(false, std::sync::atomic::Ordering::Relaxed);
            PrologError::Thrown(crate::term::FlatTerm::atomic(Cell::Atom(Atom::new(
                "$aborted",
            ))))
        }
        arith::Stop::Deadline => {
            m.check_deadline();
            m.limit_exceeded()
        }
    }
}

/// Put the generator and the context back.
fn give_back(m: &mut Machine, mut c: ArithCtx) {
    std::mem::swap(&mut c.rng, m.ext::<Rng>());
    *ctx(m) = c;
}

/// The integer operators of the fast path, interned once per process.
struct FastOps {
    int_div: Atom,
    modulo: Atom,
    rem: Atom,
    shr: Atom,
    shl: Atom,
    and: Atom,
    or: Atom,
    min: Atom,
    max: Atom,
    abs: Atom,
}

fn fast_ops() -> &'static FastOps {
    static OPS: OnceLock<FastOps> = OnceLock::new();
    OPS.get_or_init(|| FastOps {
        int_div: Atom::new("//"),
        modulo: Atom::new("mod"),
        rem: Atom::new("rem"),
        shr: Atom::new(">>"),
        shl: Atom::new("<<"),
        and: Atom::new("/\\"),
        or: Atom::new("\\/"),
        min: Atom::new("min"),
        max: Atom::new("max"),
        abs: Atom::new("abs"),
    })
}

/// How deep the fast path looks into an expression: `(H * 31 + 4) mod P`
/// is three levels. Deeper expressions, and every case the fast path does
/// not know (floats, big integers, `/`, an overflow, a zero divisor, a
/// shift out of range), go to the full evaluator, which also raises the
/// errors.
const FAST_DEPTH: u32 = 4;

/// `t` evaluated with checked `i64` arithmetic when it is a small integer
/// or an integer operator of the table above over such expressions, at
/// most [`FAST_DEPTH`] deep; `None` for anything else. Each operator has
/// its ISO meaning: `//` truncates toward zero (the default of the
/// `integer_rounding_function` flag), `mod` takes the divisor's sign, `rem`
/// the dividend's, `>>` is an arithmetic shift.
#[inline]
pub(crate) fn fast_eval(m: &Machine, t: Cell) -> Option<i64> {
    operand(m, t, FAST_DEPTH)
}

/// An operand: a small integer at once, a compound through the fast path
/// one level down.
#[inline(always)]
fn operand(m: &Machine, c: Cell, depth: u32) -> Option<i64> {
    match m.deref(c) {
        Cell::Int(i) => Some(i),
        t @ Cell::Cmp(_) => fast_eval_at(m, t, depth),
        _ => None,
    }
}

fn fast_eval_at(m: &Machine, t: Cell, depth: u32) -> Option<i64> {
    let t = m.deref(t);
    match t {
        Cell::Int(i) => Some(i),
        Cell::Cmp(a) if depth > 0 => match m.heap.cell(a) {
            Cell::Fun(f, 2) => {
                let x = operand(m, m.heap.cell(a + 1), depth - 1)?;
                let y = operand(m, m.heap.cell(a + 2), depth - 1)?;
                binary(f, x, y)
            }
            Cell::Fun(f, 1) => unary(f, operand(m, m.heap.cell(a + 1), depth - 1)?),
            _ => None,
        },
        _ => None,
    }
}

/// An expression of a clause's body, evaluated as [`fast_eval`] does but
/// straight from the clause's template (`cl`, template cell `t`), its
/// variables the frame's at `vars`: `N1 is N - 1` needs no `N - 1` built
/// on the heap first (building it was a fifth of a counting loop's
/// instructions). A variable's value is read through the frame and
/// evaluated as a heap term.
///
/// The commonest shapes, a number, a variable, and an operator over two of
/// those (`N - 1`, `X + Y`), are evaluated here without the recursive walk,
/// whose calls cost more than the arithmetic.
///
/// With `FRAME` false the variables are the head's slots instead
/// (`Machine::enter_clause` running a body's inline prefix); a slot not
/// yet set is an unbound variable, which the fast path leaves to the
/// builtin.
#[inline(always)]
pub(crate) fn fast_eval_template<const FRAME: bool>(
    m: &Machine,
    cl: &Clause,
    t: Cell,
    vars: u32,
) -> Option<i64> {
    // A number or a variable bound to a small integer.
    let simple = |c: Cell| match c {
        Cell::Int(i) => Some(i),
        Cell::Ref(n) => match m.deref(variable::<FRAME>(m, n, vars)?) {
            Cell::Int(i) => Some(i),
            _ => None,
        },
        _ => None,
    };
    match t {
        Cell::Int(i) => Some(i),
        Cell::Ref(n) => operand(m, variable::<FRAME>(m, n, vars)?, FAST_DEPTH),
        Cell::Cmp(a) => {
            if let Cell::Fun(f, 2) = cl.template_cell(a) {
                if let (Some(x), Some(y)) = (
                    simple(cl.template_cell(a + 1)),
                    simple(cl.template_cell(a + 2)),
                ) {
                    return binary(f, x, y);
                }
            }
            template_operand::<FRAME>(m, cl, t, vars, FAST_DEPTH)
        }
        _ => None,
    }
}

/// Variable `n` of the clause: the frame's cell, or the slot's value
/// (`None` for a slot not set yet).
#[inline(always)]
fn variable<const FRAME: bool>(m: &Machine, n: u32, vars: u32) -> Option<Cell> {
    if FRAME {
        Some(Cell::Ref(vars + n))
    } else {
        let s = m.slot(n);
        (!is_unset(s)).then_some(s)
    }
}

fn template_operand<const FRAME: bool>(
    m: &Machine,
    cl: &Clause,
    t: Cell,
    vars: u32,
    depth: u32,
) -> Option<i64> {
    let down = |c: Cell| template_operand::<FRAME>(m, cl, c, vars, depth - 1);
    match t {
        Cell::Int(i) => Some(i),
        Cell::Ref(n) => operand(m, variable::<FRAME>(m, n, vars)?, depth),
        Cell::Cmp(a) if depth > 0 => match cl.template_cell(a) {
            Cell::Fun(f, 2) => {
                let x = down(cl.template_cell(a + 1))?;
                let y = down(cl.template_cell(a + 2))?;
                binary(f, x, y)
            }
            Cell::Fun(f, 1) => unary(f, down(cl.template_cell(a + 1))?),
            _ => None,
        },
        _ => None,
    }
}

/// A binary operator of the fast path over small integers; `None` for an
/// operator it does not know, an overflow, a zero divisor or a shift out
/// of range.
#[inline(always)]
fn binary(f: Atom, x: i64, y: i64) -> Option<i64> {
    // The three commonest first, by the engine's own atoms; the table only
    // for the rest.
    if f == atoms::PLUS {
        return x.checked_add(y);
    } else if f == atoms::MINUS {
        return x.checked_sub(y);
    } else if f == atoms::STAR {
        return x.checked_mul(y);
    }
    let ops = fast_ops();
    if f == ops.int_div {
        x.checked_div(y)
    } else if f == ops.modulo {
        let r = x.checked_rem(y)?;
        Some(if r != 0 && (r < 0) != (y < 0) {
            r + y
        } else {
            r
        })
    } else if f == ops.rem {
        x.checked_rem(y)
    } else if f == ops.shr {
        match y {
            0..=63 => Some(x >> y),
            64.. => Some(if x < 0 { -1 } else { 0 }),
            _ => None,
        }
    } else if f == ops.shl {
        match y {
            0..=62 => {
                let r = x << y;
                (r >> y == x).then_some(r)
            }
            _ => None,
        }
    } else if f == ops.and {
        Some(x & y)
    } else if f == ops.or {
        Some(x | y)
    } else if f == ops.min {
        Some(x.min(y))
    } else if f == ops.max {
        Some(x.max(y))
    } else {
        None
    }
}

/// A unary operator of the fast path (`-`, `abs`).
#[inline(always)]
fn unary(f: Atom, x: i64) -> Option<i64> {
    if f == atoms::MINUS {
        x.checked_neg()
    } else if f == fast_ops().abs {
        x.checked_abs()
    } else {
        None
    }
}

/// `?X is +Expr`.
fn is(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if let Some(v) = fast_eval(m, args[1]) {
        return Ok(m.unify(args[0], Cell::Int(v)));
    }
    let mut c = with_engine_rng(m);
    let r = arith::eval(&m.heap, args[1], &mut c);
    let stop = c.stopped.take();
    give_back(m, c);
    if let Some(s) = stop {
        return Err(stopped(m, s));
    }
    after_big_work(m);
    let v = arith::num_to_cell(&mut m.heap, r?);
    Ok(m.unify(args[0], v))
}

/// Big integers of millions of bits take seconds to make, in one call:
/// the next call then polls (Ctrl-C, `call_with_time_limit/2`) instead of
/// 4,096 calls later (a loop of such powers under a time limit of 0.1 s
/// ran for hours; found by the `run_program` fuzz target). The bits are
/// counted over calls: a recursion whose every call makes a power of
/// 660,000 bits (15 ms) polled only every 4,096 calls too.
fn after_big_work(m: &mut Machine) {
    if arith::big_bits_past(1 << 20) {
        m.poll_soon();
    }
}

/// The six arithmetic comparisons (ISO 8.7), each an entry of the table
/// below that names its operator.
fn compare(m: &mut Machine, args: &[Cell], op: CmpOp) -> PResult<bool> {
    if let (Some(x), Some(y)) = (fast_eval(m, args[0]), fast_eval(m, args[1])) {
        return Ok(match op {
            CmpOp::Lt => x < y,
            CmpOp::Gt => x > y,
            CmpOp::Le => x <= y,
            CmpOp::Ge => x >= y,
            CmpOp::Eq => x == y,
            CmpOp::Ne => x != y,
        });
    }
    let mut c = with_engine_rng(m);
    let r = arith::arith_compare(&m.heap, args[0], args[1], op, &mut c);
    let stop = c.stopped.take();
    give_back(m, c);
    if let Some(s) = stop {
        return Err(stopped(m, s));
    }
    after_big_work(m);
    r
}

/// This file's table.
pub const ARITH: &[Builtin] = &[
    builtin!(
        "is",
        2,
        Det(is),
        "?number, +evaluable",
        "X is the value of the arithmetic expression.",
        true
    ),
    builtin!(
        "<",
        2,
        Det(|m, a| compare(m, a, CmpOp::Lt)),
        "+evaluable, +evaluable",
        "Arithmetic less than.",
        true
    ),
    builtin!(
        ">",
        2,
        Det(|m, a| compare(m, a, CmpOp::Gt)),
        "+evaluable, +evaluable",
        "Arithmetic greater than.",
        true
    ),
    builtin!(
        "=<",
        2,
        Det(|m, a| compare(m, a, CmpOp::Le)),
        "+evaluable, +evaluable",
        "Arithmetic less than or equal.",
        true
    ),
    builtin!(
        ">=",
        2,
        Det(|m, a| compare(m, a, CmpOp::Ge)),
        "+evaluable, +evaluable",
        "Arithmetic greater than or equal.",
        true
    ),
    builtin!(
        "=:=",
        2,
        Det(|m, a| compare(m, a, CmpOp::Eq)),
        "+evaluable, +evaluable",
        "Arithmetic equality.",
        true
    ),
    builtin!(
        "=\\=",
        2,
        Det(|m, a| compare(m, a, CmpOp::Ne)),
        "+evaluable, +evaluable",
        "Arithmetic inequality.",
        true
    ),
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::machine::database::Database;
    use std::sync::Arc;

    /// Every answer of the fast path is the full evaluator's, over random
    /// integer expressions of every operator it knows (and some it does
    /// not) on the operands where they differ: zero, one, the signs, the
    /// shift bounds, the ends of `i64`.
    #[test]
    fn the_fast_path_answers_as_the_evaluator_does() {
        let mut m = Machine::new(Arc::new(Database::new()));
        let names = [
            "+", "-", "*", "//", "mod", "rem", ">>", "<<", "/\\", "\\/", "min", "max", "/", "xor",
        ];
        let leaves = [
            0,
            1,
            -1,
            2,
            -2,
            7,
            -7,
            10,
            62,
            63,
            64,
            65,
            -64,
            1000000007,
            i64::MAX,
            i64::MIN,
            i64::MIN + 1,
        ];
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = move |n: usize| {
            seed ^= seed << 13;
            seed ^= seed >> 7;
            seed ^= seed << 17;
            (seed % n as u64) as usize
        };
        let (mut fast, mut total) = (0, 0);
        for _ in 0..20_000 {
            // An expression two or three levels deep, built bottom up.
            let mut t = Cell::Int(leaves[next(leaves.len())]);
            for _ in 0..1 + next(3) {
                let other = Cell::Int(leaves[next(leaves.len())]);
                t = match next(8) {
                    0 => m.heap.compound(Atom::new("-"), &[t]),
                    1 => m.heap.compound(Atom::new("abs"), &[t]),
                    k => {
                        let op = Atom::new(names[next(names.len())]);
                        if k % 2 == 0 {
                            m.heap.compound(op, &[t, other])
                        } else {
                            m.heap.compound(op, &[other, t])
                        }
                    }
                };
            }
            total += 1;
            let Some(v) = fast_eval(&m, t) else {
                continue;
            };
            fast += 1;
            let mut c = ArithCtx::default();
            let full = arith::eval(&m.heap, t, &mut c).map(|n| arith::num_to_cell(&mut m.heap, n));
            match full {
                Ok(Cell::Int(w)) => {
                    assert_eq!(v, w, "{:?}", crate::machine::copy::flat_of(&m.heap, t))
                }
                other => panic!(
                    "fast path {v}, evaluator {:?} for {:?}",
                    other.is_ok(),
                    crate::machine::copy::flat_of(&m.heap, t)
                ),
            }
        }
        // Not vacuous: most expressions take the fast path, some do not.
        assert!(fast > total / 3 && fast < total, "{fast} of {total}");
    }
}
