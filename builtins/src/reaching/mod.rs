//! Reaching: grasps, `reachable`, `blocking`, where to stand, and pointing
//! the head (predicates.md sections 3 and 4; issue 5).
//!
//! `grasps.rs` turns a KB's grasps (`kb/grasps.pl`) into gripper poses for
//! an object as the robot sees it, `reach.rs` asks the inverse kinematics
//! (`crate::kinematics`) for each grasp and arm and collects what the
//! robot's links collide with in the configurations found, `stand.rs`
//! samples base poses around an object, and `predicates.rs` holds the
//! natives that `prelude/reaching.pl` wraps. Every random choice (IK
//! restarts, sampled bases) comes from the engine's one seeded generator.

pub mod grasps;
pub mod predicates;
pub mod reach;
pub mod stand;
