//! Terms: atoms, cells, owned flat terms, and the heap-independent views the
//! writer and comparison use.

pub mod atom;
pub mod cell;
pub mod chars;
pub mod cycles;
pub mod flat;
pub mod store;
#[cfg(test)]
pub(crate) mod test_terms;
pub mod write;

pub use atom::{atoms, Atom};
pub use cell::Cell;
pub use flat::FlatTerm;
pub use store::Store;
pub use write::{write_term, WriteOptions};
