//! Tables of values named by handle terms (`'$world'(N)`, a timeline's
//! handle), reclaimed when nothing can reach them any more.
//!
//! Projection makes a world per event per branch, so a table that only
//! grows is a leak. The rule, for every entry:
//!
//! - An entry made by [`create`] is owned by the trail: backtracking over
//!   its creation reclaims it (an undo entry on the machine's trail), as
//!   backtracking reclaims the heap cells made after a choicepoint. The end
//!   of a toplevel query or a directive undoes its trail, so an entry made
//!   there lives until the query ends.
//! - A copy of its handle that escapes backtracking keeps it alive: carried
//!   in a `findall/3` bag or a thrown ball, it is pinned until backtracking
//!   over the point where that copy came back onto the heap (the findall's
//!   list, the catcher's ball); kept in the program (`assert/1`), a global
//!   variable (`nb_setval/2`) or a flag, it is kept until freed explicitly
//!   ([`HandleTable::free`], `world_free/1` for worlds), since those stores
//!   never say when they forget a copy. The interpreter reports escapes
//!   through its handle hook ([`envision_interpreter::machine::handles`]);
//!   [`escape`] is the hook's body.
//! - Entries made by [`HandleTable::insert_kept`] (the initial world) are
//!   never reclaimed.
//! - Ids are never reused within a table, so a handle whose entry is gone
//!   is `existence_error`, never another value.
//!
//! A table lives in an engine's `ext` state; a [`Handles`] implementation
//! says where, so that an undo closure (which gets only the machine) finds
//! it again. The timeline table can use the same: `create` where a
//! timeline is made, `escape` in its registered hook.

use envision_interpreter::machine::handles::Escape;
use envision_interpreter::Machine;
use rustc_hash::FxHashMap;

/// Where a table lives, and which of its entries must outlive their owners
/// (the current world).
pub trait Handles: 'static {
    /// The values named.
    type Value: 'static;
    /// The engine's table.
    fn table(m: &mut Machine) -> &mut HandleTable<Self::Value>;
    /// Is entry `id` in use in a way the table cannot see? It is then not
    /// reclaimed when its owners go (it stays until freed explicitly).
    fn in_use(_m: &mut Machine, _id: usize) -> bool {
        false
    }
}

struct Entry<T> {
    value: T,
    /// Backtracking has not undone the creation yet.
    scoped: bool,
    /// Carried copies not yet back on the heap and backtracked over.
    pins: u32,
    /// A copy went where no one says when it is forgotten, or the entry is
    /// permanent: only an explicit free reclaims it.
    kept: bool,
}

impl<T> Entry<T> {
    fn unreachable(&self) -> bool {
        !self.scoped && self.pins == 0 && !self.kept
    }
}

/// Values by id; see the module documentation for the reclamation rule.
pub struct HandleTable<T> {
    entries: FxHashMap<usize, Entry<T>>,
    next: usize,
    reclaimed: u64,
}

impl<T> Default for HandleTable<T> {
    fn default() -> Self {
        HandleTable {
            entries: FxHashMap::default(),
            next: 0,
            reclaimed: 0,
        }
    }
}

impl<T: Clone> Clone for HandleTable<T> {
    /// A copy for another engine: every entry is kept there (that engine's
    /// trail does not own them).
    fn clone(&self) -> Self {
        let entries = self
            .entries
            .iter()
            .map(|(&k, e)| {
                (
                    k,
                    Entry {
                        value: e.value.clone(),
                        scoped: false,
                        pins: 0,
                        kept: true,
                    },
                )
            })
            .collect();
        HandleTable {
            entries,
            next: self.next,
            reclaimed: self.reclaimed,
        }
    }
}

/// Counts for `world_statistics/1` and tests.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TableStats {
    /// Entries alive now.
    pub live: usize,
    /// Entries made so far.
    pub created: usize,
    /// Entries reclaimed so far (by backtracking or freed).
    pub reclaimed: u64,
    /// Live entries that only an explicit free reclaims.
    pub kept: usize,
}

impl<T> HandleTable<T> {
    /// A permanent entry (never reclaimed by backtracking).
    pub fn insert_kept(&mut self, value: T) -> usize {
        self.insert(value, false, true)
    }

    /// The value of entry `id`, if it is alive.
    pub fn get(&self, id: usize) -> Option<&T> {
        self.entries.get(&id).map(|e| &e.value)
    }

    /// The value of entry `id`, to change it.
    pub fn get_mut(&mut self, id: usize) -> Option<&mut T> {
        self.entries.get_mut(&id).map(|e| &mut e.value)
    }

    /// Is entry `id` alive?
    pub fn contains(&self, id: usize) -> bool {
        self.entries.contains_key(&id)
    }

    /// Reclaim entry `id` now, whoever holds its handle (`world_free/1`).
    pub fn free(&mut self, id: usize) -> Option<T> {
        let e = self.entries.remove(&id)?;
        self.reclaimed += 1;
        Some(e.value)
    }

    /// Live entries, entries made, entries reclaimed.
    pub fn stats(&self) -> TableStats {
        TableStats {
            live: self.entries.len(),
            created: self.next,
            reclaimed: self.reclaimed,
            kept: self.entries.values().filter(|e| e.kept).count(),
        }
    }

    /// The values alive, by ascending id (the table is consumed).
    pub fn into_values(self) -> Vec<T> {
        let mut v: Vec<(usize, T)> = self
            .entries
            .into_iter()
            .map(|(k, e)| (k, e.value))
            .collect();
        v.sort_unstable_by_key(|(k, _)| *k);
        v.into_iter().map(|(_, t)| t).collect()
    }

    /// The ids alive, ascending.
    pub fn ids(&self) -> Vec<usize> {
        let mut v: Vec<usize> = self.entries.keys().copied().collect();
        v.sort_unstable();
        v
    }

    fn insert_scoped(&mut self, value: T) -> usize {
        self.insert(value, true, false)
    }

    /// A new entry under an id never used before in this table.
    fn insert(&mut self, value: T, scoped: bool, kept: bool) -> usize {
        let id = self.next;
        self.next += 1;
        self.entries.insert(
            id,
            Entry {
                value,
                scoped,
                pins: 0,
                kept,
            },
        );
        id
    }

    /// Mark entry `id`; `Some(true)` when it has just become unreachable.
    fn update(&mut self, id: usize, f: impl FnOnce(&mut Entry<T>)) -> bool {
        match self.entries.get_mut(&id) {
            Some(e) => {
                f(e);
                e.unreachable()
            }
            None => false,
        }
    }

    fn reclaim(&mut self, id: usize) {
        if self.entries.remove(&id).is_some() {
            self.reclaimed += 1;
        }
    }
}

impl<T> std::ops::Index<usize> for HandleTable<T> {
    type Output = T;
    /// Entry `id`, which the caller has checked is alive (`terms::world`
    /// does); a dead id is a bug in the caller, not bad user input.
    fn index(&self, id: usize) -> &T {
        match self.entries.get(&id) {
            Some(e) => &e.value,
            None => panic!("handle {id} used after it was reclaimed"),
        }
    }
}

impl<T> std::ops::IndexMut<usize> for HandleTable<T> {
    fn index_mut(&mut self, id: usize) -> &mut T {
        match self.entries.get_mut(&id) {
            Some(e) => &mut e.value,
            None => panic!("handle {id} used after it was reclaimed"),
        }
    }
}

/// Reclaim `id` if it is unreachable and not in use.
fn settle<H: Handles>(m: &mut Machine, id: usize, unreachable: bool) {
    if unreachable && !H::in_use(m, id) {
        H::table(m).reclaim(id);
    }
}

/// A new entry owned by the trail: reclaimed when backtracking undoes this
/// call, unless a copy of its handle escaped.
pub fn create<H: Handles>(m: &mut Machine, value: H::Value) -> usize {
    let id = H::table(m).insert_scoped(value);
    m.push_undo(Box::new(move |m: &mut Machine| {
        let gone = H::table(m).update(id, |e| e.scoped = false);
        settle::<H>(m, id, gone);
    }));
    id
}

/// What a copy of handle `id` going `how` means for its entry: the body of
/// a handle kind's hook.
pub fn escape<H: Handles>(m: &mut Machine, id: i64, how: Escape) {
    let Ok(id) = usize::try_from(id) else {
        return;
    };
    if !H::table(m).contains(id) {
        return;
    }
    match how {
        Escape::Kept => {
            H::table(m).update(id, |e| e.kept = true);
        }
        Escape::Carried => {
            H::table(m).update(id, |e| e.pins += 1);
        }
        Escape::Dropped => {
            let gone = H::table(m).update(id, |e| e.pins = e.pins.saturating_sub(1));
            settle::<H>(m, id, gone);
        }
        Escape::Returned => {
            // The carried copy is on the heap now, where backtracking
            // reclaims it: the pin goes when backtracking passes here.
            m.push_undo(Box::new(move |m: &mut Machine| {
                let gone = H::table(m).update(id, |e| e.pins = e.pins.saturating_sub(1));
                settle::<H>(m, id, gone);
            }));
        }
    }
}
