//! Limits as errors: `call_with_inference_limit/3` and
//! `call_with_time_limit/2,3` (SWI-Prolog's), whose Prolog parts are in
//! `prelude/limits.pl`.
//!
//! The machine holds one inference limit (an absolute count) and one
//! deadline and checks them where it counts inferences and polls for
//! Ctrl-C; these natives read and set them, so that a nested call installs
//! the tighter of its own and the one around it and puts the outer one back
//! on every way out (success, failure, exception). The handlers are
//! natives, because a native runs whatever the count: Prolog code there
//! could be stopped by the very limit it is putting back. Nothing here
//! keeps state of its own.

use crate::machine::database::{Builtin, NativeFn::Det};
use crate::machine::error::{PResult, PrologError};
use crate::machine::Machine;
use crate::term::{Atom, Cell, FlatTerm};
use std::sync::OnceLock;
use std::time::{Duration, Instant};

/// The instant deadlines are measured from, as seconds in Prolog.
fn epoch() -> Instant {
    static EPOCH: OnceLock<Instant> = OnceLock::new();
    *EPOCH.get_or_init(Instant::now)
}

/// An inference limit as Prolog sees it: the count, or `none`.
fn limit_cell(n: u64) -> Cell {
    match i64::try_from(n) {
        Ok(i) if n != u64::MAX => Cell::Int(i),
        _ => Cell::Atom(Atom::new("none")),
    }
}

/// `'$inference_limit'(-Limit)`: the absolute inference count at which the
/// running call stops, or `none`.
fn inference_limit(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let v = limit_cell(m.inference_limit());
    Ok(m.unify(args[0], v))
}

/// `'$set_inference_limit'(+Limit)`: an absolute count, or `none`.
fn set_inference_limit(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let limit = match m.deref(args[0]) {
        Cell::Int(n) => u64::try_from(n).unwrap_or(0),
        Cell::Atom(a) if a.name() == "none" => u64::MAX,
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        c => return Err(PrologError::type_err("integer", c)),
    };
    m.set_inference_limit(limit);
    Ok(true)
}

/// The calls `call_with_inference_limit/3` itself makes once its limit is
/// in force, before the goal's first (its helper clause, the choicepoint
/// count, `call/1`, the closing count): they are not the goal's, so that
/// `true` runs in a limit of 0 and `g(X)` over facts in 1.
const WRAPPER_INFERENCES: u64 = 6;

/// `'$inference_limit_push'(+Limit, -Old, -New)`: put in force the tighter
/// of the limit around (Old, or `none`) and Limit inferences from now;
/// New is the one in force. Limit must be a non-negative integer
/// (SWI-Prolog's errors: `instantiation_error`, `type_error(integer, L)`,
/// `domain_error(not_less_than_zero, L)`).
fn inference_limit_push(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let limit = match m.deref(args[0]) {
        Cell::Int(n) if n >= 0 => n as u64,
        c @ Cell::Int(_) => return Err(PrologError::domain_err("not_less_than_zero", c)),
        Cell::Big(b) if m.heap.big_arc(b).sign() == num_bigint::Sign::Minus => {
            return Err(PrologError::domain_err("not_less_than_zero", Cell::Big(b)))
        }
        Cell::Big(_) => u64::MAX / 2,
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        c => return Err(PrologError::type_err("integer", c)),
    };
    let old = m.inference_limit();
    let own = m
        .inferences
        .saturating_add(limit)
        .saturating_add(WRAPPER_INFERENCES)
        .min(u64::MAX - 1);
    let new = old.min(own);
    if !m.unify(args[1], limit_cell(old)) || !m.unify(args[2], limit_cell(new)) {
        return Ok(false);
    }
    m.set_inference_limit(new);
    Ok(true)
}

/// `'$choice_count'(-N)`: the number of choicepoints now.
fn choice_count(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let n = m.choice_count() as i64;
    Ok(m.unify(args[0], Cell::Int(n)))
}

/// `'$cwil_ball'(+Ball, +Old, -Result)`: the handler of
/// `call_with_inference_limit/3`: put the outer limit (Old) back; if Ball
/// is `inference_limit_exceeded` and the outer limit is not exceeded too,
/// the call's Result is `inference_limit_exceeded`; anything else is thrown
/// on.
fn cwil_ball(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_inference_limit(m, &args[1..2])?;
    let ours = matches!(m.deref(args[0]), Cell::Atom(a) if a.name() == "inference_limit_exceeded")
        && m.inferences <= m.inference_limit();
    if ours {
        let r = Cell::Atom(Atom::new("inference_limit_exceeded"));
        return Ok(m.unify(args[2], r));
    }
    let ball = crate::machine::copy::flat_of(&m.heap, args[0]);
    Err(PrologError::Thrown(ball))
}

/// A deadline as Prolog sees it: seconds since the process's epoch, or
/// `none`.
fn deadline_cell(d: Option<Instant>) -> Cell {
    match d {
        Some(d) => Cell::Flt(d.saturating_duration_since(epoch()).as_secs_f64()),
        None => Cell::Atom(Atom::new("none")),
    }
}

/// `'$time_deadline'(-Deadline)`: as `deadline_cell` writes it.
fn time_deadline(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let v = deadline_cell(m.deadline());
    Ok(m.unify(args[0], v))
}

/// `'$set_time_deadline'(+Deadline)`: as `'$time_deadline'/1` gives it.
fn set_time_deadline(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let deadline = match m.deref(args[0]) {
        Cell::Flt(f) if f.is_finite() && f >= 0.0 => {
            Some(epoch() + Duration::from_secs_f64(f.min(1.0e9)))
        }
        Cell::Atom(a) if a.name() == "none" => None,
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        c => return Err(PrologError::type_err("float", c)),
    };
    m.set_deadline(deadline);
    Ok(true)
}

/// `'$time_limit_push'(+Seconds, -Old)`: put in force the earlier of the
/// deadline around (Old, as `'$time_deadline'/1` gives it) and `Seconds`
/// (a positive number) from now.
fn time_limit_push(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let secs = match m.deref(args[0]) {
        Cell::Int(n) => n as f64,
        Cell::Flt(f) => f,
        Cell::Big(_) => 1.0e9,
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        c => return Err(PrologError::type_err("number", c)),
    };
    // NaN is not positive either: the clamp keeps it out of Duration.
    let secs = if secs.is_nan() {
        0.0
    } else {
        secs.clamp(0.0, 1.0e9)
    };
    let old = m.deadline();
    if !m.unify(args[1], deadline_cell(old)) {
        return Ok(false);
    }
    let own = Instant::now() + Duration::from_secs_f64(secs);
    m.set_deadline(Some(old.map_or(own, |o| o.min(own))));
    Ok(true)
}

/// `'$ctl_ball'(+Ball, +Old, +Context)`: the handler of
/// `call_with_time_limit/2,3`: put the outer deadline (Old) back and throw
/// Ball on. The machine's own `time_limit_exceeded` is this call's when the
/// outer deadline has not passed too: it is then thrown as
/// `time_limit_exceeded` (no Context, `'$no_ctx'`) or
/// `time_limit_exceeded(Context)`, as SWI-Prolog's library(time) does.
fn ctl_ball(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    set_time_deadline(m, &args[1..2])?;
    let outer_passed = m.check_deadline();
    let raw = matches!(m.deref(args[0]), Cell::Atom(a) if a.name() == "time_limit_exceeded");
    if raw && !outer_passed {
        let ctx = m.deref(args[2]);
        let ball = match ctx {
            Cell::Atom(a) if a.name() == "$no_ctx" => {
                FlatTerm::atomic(Cell::Atom(Atom::new("time_limit_exceeded")))
            }
            _ => {
                let b = m.heap.compound(Atom::new("time_limit_exceeded"), &[ctx]);
                crate::machine::copy::flat_of(&m.heap, b)
            }
        };
        return Err(PrologError::Thrown(ball));
    }
    let ball = crate::machine::copy::flat_of(&m.heap, args[0]);
    Err(PrologError::Thrown(ball))
}

/// `sleep(+Seconds)`: wait for Seconds (a number; not positive: return at
/// once), as SWI-Prolog. The wait is cut short by Ctrl-C (`'$aborted'`,
/// as a running query is) and by the deadline of `call_with_time_limit/2`
/// (`time_limit_exceeded`): it sleeps in slices of at most 10 ms.
fn sleep(m: &mut Machine, args: &[Cell]) -> PResult<bool> {
    let secs = match m.deref(args[0]) {
        Cell::Int(n) => n as f64,
        Cell::Flt(f) => f,
        Cell::Big(b) if m.heap.big_arc(b).sign() == num_bigint::Sign::Minus => 0.0,
        Cell::Big(_) => 1.0e9,
        Cell::Ref(_) => return Err(PrologError::Instantiation),
        c => return Err(PrologError::type_err("float", c)),
    };
    if secs.is_nan() || secs <= 0.0 {
        return Ok(true);
    }
    let end = Instant::now() + Duration::from_secs_f64(secs.min(1.0e9));
    loop {
        if m.interrupt
            .swap(false, std::sync::atomic::Ordering::Relaxed)
        {
            let ball = FlatTerm::atomic(Cell::Atom(Atom::new("$aborted")));
            return Err(PrologError::Thrown(ball));
        }
        if m.check_deadline() {
            return Err(m.limit_exceeded());
        }
        let now = Instant::now();
        if now >= end {
            return Ok(true);
        }
        let mut slice = (end - now).min(Duration::from_millis(10));
        if let Some(d) = m.deadline() {
            slice = slice.min(d.saturating_duration_since(now));
        }
        std::thread::sleep(slice);
    }
}

/// This file's table.
pub const LIMITS: &[Builtin] = &[
    builtin!(
        "$inference_limit",
        1,
        Det(inference_limit),
        "-integer",
        "Internal: the inference count at which the running call stops, or none.",
        false
    ),
    builtin!(
        "$set_inference_limit",
        1,
        Det(set_inference_limit),
        "+integer",
        "Internal: set the inference limit (an absolute count, or none).",
        false
    ),
    builtin!(
        "$inference_limit_push",
        3,
        Det(inference_limit_push),
        "+integer, -integer, -integer",
        "Internal: put the tighter of the limit around and Limit inferences from now in force.",
        false
    ),
    builtin!(
        "$cwil_ball",
        3,
        Det(cwil_ball),
        "+term, +integer, -atom",
        "Internal: the handler of call_with_inference_limit/3.",
        false
    ),
    builtin!(
        "$choice_count",
        1,
        Det(choice_count),
        "-integer",
        "Internal: the number of choicepoints.",
        false
    ),
    builtin!(
        "$time_deadline",
        1,
        Det(time_deadline),
        "-float",
        "Internal: the deadline of call_with_time_limit/2, or none.",
        false
    ),
    builtin!(
        "$set_time_deadline",
        1,
        Det(set_time_deadline),
        "+float",
        "Internal: set the deadline (seconds since the epoch, or none).",
        false
    ),
    builtin!(
        "$time_limit_push",
        2,
        Det(time_limit_push),
        "+number, -float",
        "Internal: put the earlier of the deadline around and Seconds from now in force.",
        false
    ),
    builtin!(
        "$ctl_ball",
        3,
        Det(ctl_ball),
        "+term, +float, +term",
        "Internal: the handler of call_with_time_limit/2,3.",
        false
    ),
    builtin!(
        "sleep",
        1,
        Det(sleep),
        "+number",
        "Wait Seconds; Ctrl-C and the deadline of call_with_time_limit/2 cut it short.",
        false
    ),
];
