//! Kinematics of URDF models: chains from a base link to a tip link
//! ([`chain`]), inverse kinematics on them ([`ik`]) and pointing a camera
//! ([`head`]).
//!
//! This is library code without Prolog: the reaching predicates
//! (`reachable/3`, `blocking/4`, `look_at/2`, ...) are built on it. The
//! API is the one agreed in the project's kinematics brief (`Chain`,
//! `ik::solve`, `head::point_at`), unchanged; additions: `Chain::new_at`
//! (mimic joints outside the chain at a model's values), `normalize`,
//! `within_limits`, `reach`, `within_reach`, `pose_within_reach`, `chain::wrap_angle`;
//! `ik::solve_with_stats` and `IkStats` (work counted for benchmarks),
//! `ik::rotation_vector`; `head::pointing_error` and `POINT_TOL`.
//! Everything is in `f64` (glam's `DVec3`/`DQuat` for the frames, nalgebra
//! for the small linear solves), and every random choice comes from the
//! engine's seeded `Rng`, passed in.

pub mod chain;
pub mod head;
pub mod ik;

pub use chain::{Chain, ChainError};
pub use head::point_at;
pub use ik::{solve, IkMode, IkOptions, IkSolution};
