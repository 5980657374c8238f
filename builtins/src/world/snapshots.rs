//! The worlds of one engine: handles, the current world and the physics
//! flags. (Sampling draws from the engine's one generator, the system
//! library's `Rng`, which `set_random(seed(N))` seeds.)
//!
//! Worlds are values named by `'$world'(N)` handles, kept in a
//! [`HandleTable`]: `world_copy/2` makes a copy-on-write copy owned by the
//! trail, reclaimed when backtracking undoes the copy unless a copy of its
//! handle escaped (the rule is in [`crate::handles`]). Handle numbers are
//! never reused, so a stale handle is an existence error. Changes that the
//! contract makes backtrackable (`assert_pose/2`, `assert_joint_state/3`)
//! record an undo closure on the machine's trail that names the world by
//! handle and the body by name, and checks both: no heap cell is kept (the
//! collector moves them), and the world may be gone.

use crate::handles::{self, HandleTable, Handles};
use crate::world::World;
use envision_interpreter::machine::handles::Escape;
use envision_interpreter::Machine;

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
/// `Clone` so that a projection can hand a copy to another engine (there
/// every world is kept: that engine's trail does not own them).
#[derive(Clone)]
pub struct WorldState {
    /// Every live world of this engine, by handle number.
    pub worlds: HandleTable<World>,
    /// The world the predicates without `W` use.
    pub current: usize,
    /// Physics flags.
    pub flags: PhysicsFlags,
}

impl Default for WorldState {
    fn default() -> Self {
        let mut worlds = HandleTable::default();
        // World 0, the one a KB builds, lives as long as the engine.
        let current = worlds.insert_kept(World::default());
        WorldState {
            worlds,
            current,
            flags: PhysicsFlags::default(),
        }
    }
}

impl WorldState {
    /// A state whose only world, `'$world'(0)` and current, is `w` (a
    /// projection engine's).
    pub fn starting_with(w: World, flags: PhysicsFlags) -> WorldState {
        let mut worlds = HandleTable::default();
        let current = worlds.insert_kept(w);
        WorldState {
            worlds,
            current,
            flags,
        }
    }

    /// The current world.
    pub fn current_world(&self) -> &World {
        &self.worlds[self.current]
    }
}

/// Where the worlds' table is, for the reclamation rule of
/// [`crate::handles`]: the current world is never reclaimed under the
/// engine's feet.
pub struct WorldHandles;

impl Handles for WorldHandles {
    type Value = World;
    fn table(m: &mut Machine) -> &mut HandleTable<World> {
        &mut m.ext::<WorldState>().worlds
    }
    fn in_use(m: &mut Machine, id: usize) -> bool {
        m.ext::<WorldState>().current == id
    }
}

/// Copy world `w` (a live handle) into a new handle owned by the trail:
/// two reference counts, whatever the world holds.
pub fn copy(m: &mut Machine, w: usize) -> usize {
    let c = m.ext::<WorldState>().worlds[w].clone();
    adopt(m, c)
}

/// Give a world value (a timeline's snapshot, say) a handle, owned by the
/// trail like a `world_copy/2` result.
pub fn adopt(m: &mut Machine, w: World) -> usize {
    handles::create::<WorldHandles>(m, w)
}

/// The interpreter's hook for `'$world'(N)` copies that escape
/// backtracking.
pub fn world_escape(m: &mut Machine, id: i64, how: Escape) {
    handles::escape::<WorldHandles>(m, id, how)
}
