//! The engine's error type: one variant per ISO error class (13211-1, 7.12.2),
//! turned into the standard `error(Formal, Context)` term at the boundary so
//! that `catch/3` sees exactly what an ISO system throws.

use crate::term::{Atom, Cell, FlatTerm};

/// The culprit named inside an error term.
#[derive(Clone, Debug)]
pub enum Culprit {
    /// A cell of the heap the error was raised over (valid until the engine
    /// next changes the heap; the engine builds the error term at once).
    Cell(Cell),
    /// An owned term.
    Flat(FlatTerm),
    /// `Name/Arity`, as in `existence_error(procedure, foo/2)`.
    Indicator(Atom, u32),
    /// An atom.
    Atom(Atom),
}

/// An error raised by a builtin or by the solver.
#[derive(Clone, Debug)]
pub enum PrologError {
    /// 7.12.2 a) an argument or one of its components is a variable.
    Instantiation,
    /// 7.12.2 b) `type_error(Type, Culprit)`.
    Type(Atom, Culprit),
    /// 7.12.2 c) `domain_error(Domain, Culprit)`.
    Domain(Atom, Culprit),
    /// 7.12.2 d) `existence_error(Kind, Culprit)`.
    Existence(Atom, Culprit),
    /// 7.12.2 e) `permission_error(Action, Type, Culprit)`.
    Permission(Atom, Atom, Culprit),
    /// 7.12.2 f) `representation_error(Flag)`.
    Representation(Atom),
    /// 7.12.2 g) `evaluation_error(Error)`.
    Evaluation(Atom),
    /// 7.12.2 h) `resource_error(Resource)`.
    Resource(Atom),
    /// 7.12.2 i) `syntax_error(Message)`.
    Syntax(String),
    /// `uninstantiation_error(Culprit)` (Cor.2).
    Uninstantiation(Culprit),
    /// `system_error(Message)`: the engine failed, not the program (a panic
    /// in native code becomes this, so that `catch/3` and the toplevel see
    /// an ordinary ISO error).
    System(String),
    /// A ball thrown by `throw/1`, already copied off the heap.
    Thrown(FlatTerm),
    /// `halt/0,1` unwinding to the toplevel with an exit status.
    Halt(i32),
}

/// Result of a native predicate.
pub type PResult<T> = Result<T, PrologError>;

impl PrologError {
    /// `type_error(Type, Culprit)` over a heap cell.
    pub fn type_err(ty: &str, c: Cell) -> PrologError {
        PrologError::Type(Atom::new(ty), Culprit::Cell(c))
    }
    /// `domain_error(Domain, Culprit)` over a heap cell.
    pub fn domain_err(d: &str, c: Cell) -> PrologError {
        PrologError::Domain(Atom::new(d), Culprit::Cell(c))
    }
    /// `existence_error(Kind, Culprit)` over a heap cell.
    pub fn existence_err(k: &str, c: Cell) -> PrologError {
        PrologError::Existence(Atom::new(k), Culprit::Cell(c))
    }
    /// `permission_error(Action, Type, Culprit)` over a heap cell.
    pub fn permission_err(action: &str, ty: &str, c: Cell) -> PrologError {
        PrologError::Permission(Atom::new(action), Atom::new(ty), Culprit::Cell(c))
    }
    /// `representation_error(What)`.
    pub fn representation_err(what: &str) -> PrologError {
        PrologError::Representation(Atom::new(what))
    }
    /// `system_error(Message)` for a panic's payload (the text of
    /// `panic!`, or "unknown" for a payload that is not text).
    pub fn from_panic(payload: &(dyn std::any::Any + Send)) -> PrologError {
        let msg = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "unknown".into());
        PrologError::System(format!("panic: {msg}"))
    }
    /// `evaluation_error(What)`.
    pub fn evaluation_err(what: &str) -> PrologError {
        PrologError::Evaluation(Atom::new(what))
    }
}
