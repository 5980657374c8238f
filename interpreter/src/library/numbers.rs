//! Integer enumeration and successor arithmetic that does not need the
//! expression evaluator: `between/3`, `succ/2`, `plus/3` (SWI-Prolog's
//! library(arith) builtins).

use crate::machine::database::{Builtin, NativeFn::Det, NativeFn::NonDet};
use crate::machine::error::{PResult, PrologError};
use crate::machine::Machine;
use crate::term::{Atom, Cell};
use num_bigint::BigInt;
use std::any::Any;

/// An integer argument: `Some` when bound to an integer, `None` when unbound.
fn int_arg(m: &Machine, c: Cell) -> PResult<Option<BigInt>> {
    match m.deref(c) {
        Cell::Ref(_) => Ok(None),
        Cell::Int(i) => Ok(Some(BigInt::from(i))),
        Cell::Big(i) => Ok(Some(m.heap.big_arc(i).as_ref().clone())),
        c => Err(PrologError::type_err("integer", c)),
    }
}

struct Between {
    next: BigInt,
    high: Option<BigInt>,
}

/// `between(+Low, +High, ?X)`: High may be `inf` or `infinite`.
fn between(
    m: &mut Machine,
    args: &[Cell],
    state: &mut Option<Box<dyn Any + Send>>,
) -> PResult<bool> {
    if let Some(st) = state.as_mut().and_then(|s| s.downcast_mut::<Between>()) {
        let cur = st.next.clone();
        st.next += 1;
        let last = st.high.as_ref().is_some_and(|h| cur == *h);
        if last {
            *state = None;
        }
        let v = m.heap.int(cur);
        return Ok(m.unify(args[2], v));
    }
    let low = match int_arg(m, args[0])? {
        Some(l) => l,
        None => return Err(PrologError::Instantiation),
    };
    let high = match m.deref(args[1]) {
        Cell::Atom(a) if a.name() == "inf" || a.name() == "infinite" => None,
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        _ => match int_arg(m, args[1])? {
            Some(h) => Some(h),
            None => return Err(PrologError::Instantiation),
        },
    };
    match int_arg(m, args[2])? {
        Some(x) => Ok(x >= low && high.as_ref().is_none_or(|h| x <= *h)),
        None => {
            if high.as_ref().is_some_and(|h| low > *h) {
                return Ok(false);
            }
            let last = high.as_ref().is_some_and(|h| low == *h);
            if !last {
                *state = Some(Box::new(Between {
                    next: &low + 1,
                    high,
                }));
            }
            let v = m.heap.int(low);
            Ok(m.unify(args[2], v))
        }
    }
}

/// `succ(?X, ?Y)`: Y is X + 1, both natural numbers.
fn succ(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let x = int_arg(m, args[0])?;
    let y = int_arg(m, args[1])?;
    let zero = BigInt::from(0);
    if let Some(x) = &x {
        if *x < zero {
            return Err(PrologError::Type(
                Atom::new("not_less_than_zero"),
                crate::machine::error::Culprit::Cell(m.deref(args[0])),
            ));
        }
    }
    if let Some(y) = &y {
        if *y < zero {
            return Err(PrologError::Type(
                Atom::new("not_less_than_zero"),
                crate::machine::error::Culprit::Cell(m.deref(args[1])),
            ));
        }
    }
    match (x, y) {
        (Some(x), _) => {
            let v = m.heap.int(x + 1);
            Ok(m.unify(args[1], v))
        }
        (None, Some(y)) => {
            if y == zero {
                return Ok(false);
            }
            let v = m.heap.int(y - 1);
            Ok(m.unify(args[0], v))
        }
        (None, None) => Err(PrologError::Instantiation),
    }
}

/// `plus(?X, ?Y, ?Z)`: Z is X + Y; any two determine the third.
fn plus(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let x = int_arg(m, args[0])?;
    let y = int_arg(m, args[1])?;
    let z = int_arg(m, args[2])?;
    match (x, y, z) {
        (Some(x), Some(y), _) => {
            let v = m.heap.int(x + y);
            Ok(m.unify(args[2], v))
        }
        (Some(x), None, Some(z)) => {
            let v = m.heap.int(z - x);
            Ok(m.unify(args[1], v))
        }
        (None, Some(y), Some(z)) => {
            let v = m.heap.int(z - y);
            Ok(m.unify(args[0], v))
        }
        _ => Err(PrologError::Instantiation),
    }
}

/// This file's table.
pub const NUMBERS: &[Builtin] = &[
    builtin!(
        "between",
        3,
        NonDet(between),
        "+integer, +integer, ?integer",
        "Low =< X =< High, enumerating X; High may be inf.",
        false
    ),
    builtin!(
        "succ",
        2,
        Det(succ),
        "?integer, ?integer",
        "Y is X + 1 over the natural numbers.",
        false
    ),
    builtin!(
        "plus",
        3,
        Det(plus),
        "?integer, ?integer, ?integer",
        "Z is X + Y; any two determine the third.",
        false
    ),
];
