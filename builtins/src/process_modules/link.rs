//! The process modules' one door to the timeline: the five functions of
//! the interface between `plans` and `timeline` (issue 10), re-exported
//! from `crate::timeline` so that the process modules and the designators
//! name them in one place and know nothing else of the timeline store.
//!
//! Outside a projection every one of them does nothing (and
//! `preferred_solutions` gives what `set_preferred_solutions/1` kept, or
//! nothing), so `perform/1` and `resolve/2` work on the current world for
//! a REPL user.

pub use crate::timeline::{
    advance_clock, clock, emit_event, preferred_solutions, record_designator,
};
