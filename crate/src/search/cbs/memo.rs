//! What CBS's memo tables take, and a memo with a cap. Every table the search keeps besides
//! the tree counts against the search's memory limit with it ([`map_bytes`]); the two that
//! grow with every node (the conflict splits and the MDDs) are [`CappedMemo`]s, started
//! afresh when an entry would take them past their share, so that a cache never stops a
//! long search early.

use crate::fast_hash::FastMap;
use std::hash::Hash;

/// Bytes a map's buckets hold: hashbrown keeps one control byte per bucket, and at most
/// 7/8 of its buckets full (`capacity` is that 7/8).
pub(crate) fn map_bytes<K, V>(map: &FastMap<K, V>) -> u64 {
    let entry = std::mem::size_of::<(K, V)>() + 1;
    (map.capacity() * entry * 8 / 7) as u64
}

/// A memo of a function of its key, under a memory cap. Emptying it loses only time: every
/// value is computed again, the same, when next asked for.
pub(crate) struct CappedMemo<K, V> {
    map: FastMap<K, V>,
    /// Bytes the values hold outside the map (an MDD's levels).
    held: u64,
    /// The most the memo may take: its buckets, grown, plus what the values hold.
    limit: u64,
}

impl<K: Hash + Eq, V> CappedMemo<K, V> {
    pub fn new(limit: u64) -> Self {
        CappedMemo {
            map: FastMap::default(),
            held: 0,
            limit,
        }
    }

    pub fn get(&self, key: &K) -> Option<&V> {
        self.map.get(key)
    }

    #[cfg(test)]
    pub fn len(&self) -> usize {
        self.map.len()
    }

    /// Stores `value`, which holds `held` bytes outside the map; first empties the memo if
    /// storing it (growing the map when it is full) would take the memo past its limit.
    pub fn insert(&mut self, key: K, value: V, held: u64) {
        let buckets = map_bytes(&self.map);
        let buckets_after = if self.map.len() == self.map.capacity() {
            2 * buckets
        } else {
            buckets
        };
        if buckets_after + self.held + held > self.limit {
            self.map = FastMap::default();
            self.held = 0;
        }
        self.map.insert(key, value);
        self.held += held;
    }

    /// What the memo takes now.
    pub fn bytes(&self) -> u64 {
        map_bytes(&self.map) + self.held
    }

    /// Sets a new cap (the tests' way to make a memo hold almost nothing).
    #[cfg(test)]
    pub fn set_limit(&mut self, limit: u64) {
        self.limit = limit;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_capped_memo_empties_itself_rather_than_pass_its_limit() {
        let mut memo = CappedMemo::new(1000);
        for k in 0..10_000u32 {
            memo.insert(k, k, 10);
            assert!(memo.bytes() <= 1000, "{} bytes after {k}", memo.bytes());
            assert_eq!(memo.get(&k), Some(&k));
        }
        // It was emptied along the way, and kept what came since.
        assert!(memo.len() < 100, "{}", memo.len());
        assert_eq!(memo.get(&0), None);
    }

    #[test]
    fn a_memo_under_its_limit_keeps_everything() {
        let mut memo = CappedMemo::new(u64::MAX);
        for k in 0..10_000u32 {
            memo.insert(k, (), 100);
        }
        assert_eq!(memo.len(), 10_000);
        assert!(memo.bytes() >= 10_000 * 100);
    }
}
