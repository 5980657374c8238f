//! The worlds of one engine: handles, the current world and the physics
//! flags. (Sampling draws from the engine's one generator, the system
//! library's `Rng`, which `set_random(seed(N))` seeds.)
//!
//! Worlds are values named by `'$world'(N)` handles. `world_copy/2` pushes a
//! clone; handles are never reused within an engine, so a handle kept in a
//! `findall/3` answer or a timeline stays valid. Changes that the contract
//! makes backtrackable (`assert_pose/2`, `assert_joint_state/3`) record an
//! undo closure on the machine's trail that names the world by index and
//! the body by name: no heap cell is kept (the collector moves them).

use crate::world::World;

/// The flags of section 7 of the contract.
#[derive(Clone, Debug)]
pub struct PhysicsFlags {
    /// Seconds `stable/1,2` simulates (CRAM: 0.5).
    pub stable_time: f64,
    /// Fraction of an object's pixels for `visible/3` (CRAM: 0.9).
    pub visibility_threshold: f64,
    /// `camera(Width, Height, VerticalFov, Near, Far)`.
    pub camera: (i64, i64, f64, f64, f64),
    /// `cpu`, `gpu` or `auto`.
    pub renderer: &'static str,
    /// Candidates a location designator or `poses_on/3` tries (50).
    pub max_location_samples: i64,
    /// Distance under which two bodies are in contact (1 mm).
    pub contact_tolerance: f64,
}

impl Default for PhysicsFlags {
    fn default() -> Self {
        PhysicsFlags {
            stable_time: 0.5,
            visibility_threshold: 0.9,
            // CRAM renders 320x200 with a 50 degree vertical field of
            // view, clipped at 0.1 and 10 m.
            camera: (320, 200, 50f64.to_radians(), 0.1, 10.0),
            renderer: "auto",
            max_location_samples: 50,
            contact_tolerance: 0.001,
        }
    }
}

/// The engine-local state of the world library (kept in `m.ext`). It is
/// `Clone` so that a projection can hand a copy to another engine.
#[derive(Clone)]
pub struct WorldState {
    /// Every world of this engine; the index is the handle number.
    pub worlds: Vec<World>,
    /// The world the predicates without `W` use.
    pub current: usize,
    /// Physics flags.
    pub flags: PhysicsFlags,
}

impl Default for WorldState {
    fn default() -> Self {
        WorldState {
            worlds: vec![World::default()],
            current: 0,
            flags: PhysicsFlags::default(),
        }
    }
}

impl WorldState {
    /// The current world.
    pub fn current_world(&self) -> &World {
        &self.worlds[self.current]
    }

    /// Copy world `w` into a new handle.
    pub fn copy(&mut self, w: usize) -> usize {
        let c = self.worlds[w].clone();
        self.worlds.push(c);
        self.worlds.len() - 1
    }
}
