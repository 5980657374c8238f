//! The arithmetic predicates (ISO 8.6, 8.7): `is/2` and the comparisons,
//! over the evaluator in `arith.rs`.
//!
//! The common cases of a benchmark's inner loop, `N1 is N - 1` and `N > 0`,
//! take a fast path: a binary `+ - *` or a comparison of two small integers
//! is computed with checked `i64` arithmetic without building a `Num`;
//! everything else (and any overflow) goes to the full evaluator.

use super::arith::{self, ArithCtx, CmpOp, Rng};
use crate::machine::database::{Builtin, NativeFn::Det};
use crate::machine::error::PResult;
use crate::machine::Machine;
use crate::term::{Cell, Store};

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
    c
}

/// Put the generator and the context back.
fn give_back(m: &mut Machine, mut c: ArithCtx) {
    std::mem::swap(&mut c.rng, m.ext::<Rng>());
    *ctx(m) = c;
}

/// An integer operand for the fast path.
#[inline]
fn small(m: &Machine, c: Cell) -> Option<i64> {
    match m.deref(c) {
        Cell::Int(i) => Some(i),
        _ => None,
    }
}

/// `X op Y` over two small integers, when that is what `t` is.
#[inline]
fn fast_eval(m: &Machine, t: Cell) -> Option<i64> {
    let t = m.deref(t);
    match t {
        Cell::Int(i) => Some(i),
        Cell::Cmp(a) => {
            let Cell::Fun(f, 2) = m.heap.cell(a) else {
                return None;
            };
            let x = small(m, m.heap.cell(a + 1))?;
            let y = small(m, m.heap.cell(a + 2))?;
            match f.name().as_bytes() {
                b"+" => x.checked_add(y),
                b"-" => x.checked_sub(y),
                b"*" => x.checked_mul(y),
                _ => None,
            }
        }
        _ => None,
    }
}

/// `?X is +Expr`.
fn is(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    if let Some(v) = fast_eval(m, args[1]) {
        return Ok(m.unify(args[0], Cell::Int(v)));
    }
    let mut c = with_engine_rng(m);
    let r = arith::eval(&m.heap, args[1], &mut c);
    give_back(m, c);
    let v = arith::num_to_cell(&mut m.heap, r?);
    Ok(m.unify(args[0], v))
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
    give_back(m, c);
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
