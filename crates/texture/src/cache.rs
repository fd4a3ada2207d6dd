//! The tile cache every texture file shares, bounded by `Option "limits" "texturememory"`.
//!
//! Why one cache for all textures: the limit is on the render's texture memory, not per
//! map, and the tiles worth keeping are whichever are used most recently across all maps.
//! Eviction is least-recently-used, done in a batch down to ¾ of the limit when an insert
//! would pass it, so its sort is paid once per many inserts. A tile just loaded is never
//! the one evicted, so with a limit smaller than one tile the cache holds exactly the tile
//! in use (lookups stay correct, just slow).
//!
//! Textures held whole in memory (plain images, which have no tiles to load piecemeal) are
//! *pinned*: their bytes count against the same limit, so the tiles get what is left and
//! the total stays under the limit as long as the pinned maps alone fit in it.
//!
//! Tiles are loaded outside the lock; two threads missing the same tile at once may both
//! read it (the second insert wins, both get correct data), which is cheaper than making
//! every lookup wait on a loader.

use std::collections::HashMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};

/// Which tile: a texture's id, its directory (plane × level) and the tile's index.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct TileKey {
    pub texture: u64,
    pub ifd: u32,
    pub tile: u32,
}

/// The default limit when the options set none, in bytes (RenderMan's customary 8 MB
/// is small for float textures; 256 MiB keeps a typical scene's maps resident).
pub const DEFAULT_LIMIT: usize = 256 << 20;

/// Counts, for tests and `--stats`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct CacheStats {
    /// Bytes of tiles held now.
    pub bytes: usize,
    /// Bytes of textures held whole (pinned), counted against the same limit.
    pub pinned_bytes: usize,
    /// The most bytes ever held at once.
    pub peak_bytes: usize,
    /// Tiles read from files.
    pub loads: u64,
    /// Tiles dropped to stay under the limit.
    pub evictions: u64,
}

#[derive(Debug, Default)]
struct Inner {
    map: HashMap<TileKey, (Arc<[f32]>, u64)>,
    clock: u64,
    stats: CacheStats,
}

/// A least-recently-used cache of decoded tiles under a byte limit.
#[derive(Debug)]
pub struct TileCache {
    limit: AtomicUsize,
    inner: Mutex<Inner>,
}

impl Default for TileCache {
    fn default() -> TileCache {
        TileCache::new(DEFAULT_LIMIT)
    }
}

impl TileCache {
    /// A cache holding at most `limit` bytes of tiles (but always the tile in use).
    pub fn new(limit: usize) -> TileCache {
        TileCache {
            limit: AtomicUsize::new(limit),
            inner: Mutex::new(Inner::default()),
        }
    }

    pub fn limit(&self) -> usize {
        self.limit.load(Ordering::Relaxed)
    }

    /// Changes the limit; tiles over it go at the next insert.
    pub fn set_limit(&self, limit: usize) {
        self.limit.store(limit, Ordering::Relaxed);
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Inner> {
        // A poisoned lock means a thread panicked mid-update; the map is still a valid map.
        self.inner.lock().unwrap_or_else(|e| e.into_inner())
    }

    pub fn stats(&self) -> CacheStats {
        self.lock().stats
    }

    /// The tile `key`, loaded by `load` if not held. `None` if `load` fails (the caller
    /// reads such a tile as black and reports the error).
    pub fn get<E>(
        &self,
        key: TileKey,
        load: impl FnOnce() -> Result<Vec<f32>, E>,
    ) -> Result<Arc<[f32]>, E> {
        {
            let mut inner = self.lock();
            inner.clock += 1;
            let now = inner.clock;
            if let Some((tile, used)) = inner.map.get_mut(&key) {
                *used = now;
                return Ok(tile.clone());
            }
        }
        let tile: Arc<[f32]> = load()?.into();
        let size = tile.len() * 4;
        let limit = self.limit();
        let mut inner = self.lock();
        inner.stats.loads += 1;
        let room = limit.saturating_sub(inner.stats.pinned_bytes);
        if inner.stats.bytes + size > room {
            evict(&mut inner, (room / 4 * 3).saturating_sub(size));
        }
        inner.clock += 1;
        let now = inner.clock;
        if let Some((old, _)) = inner.map.insert(key, (tile.clone(), now)) {
            inner.stats.bytes -= old.len() * 4;
        }
        inner.stats.bytes += size;
        inner.stats.peak_bytes = inner.stats.peak_bytes.max(inner.stats.bytes);
        Ok(tile)
    }

    /// Counts `bytes` of a texture held whole against the limit (until [`Self::unpin`]).
    pub fn pin(&self, bytes: usize) {
        let mut inner = self.lock();
        inner.stats.pinned_bytes += bytes;
        let room = self.limit().saturating_sub(inner.stats.pinned_bytes);
        if inner.stats.bytes > room {
            evict(&mut inner, room / 4 * 3);
        }
    }

    /// Gives back what [`Self::pin`] counted.
    pub fn unpin(&self, bytes: usize) {
        let mut inner = self.lock();
        inner.stats.pinned_bytes = inner.stats.pinned_bytes.saturating_sub(bytes);
    }

    /// Drops every tile of one texture (when its name is reloaded or the texture dropped).
    pub fn forget(&self, texture: u64) {
        let mut inner = self.lock();
        inner.map.retain(|k, _| k.texture != texture);
        inner.stats.bytes = inner.map.values().map(|(t, _)| t.len() * 4).sum();
    }
}

/// Evicts the least recently used tiles until at most `target` bytes remain.
fn evict(inner: &mut Inner, target: usize) {
    let mut by_age: Vec<(u64, TileKey, usize)> = inner
        .map
        .iter()
        .map(|(k, (t, used))| (*used, *k, t.len() * 4))
        .collect();
    by_age.sort_unstable_by_key(|e| e.0);
    for (_, key, size) in by_age {
        if inner.stats.bytes <= target {
            break;
        }
        inner.map.remove(&key);
        inner.stats.bytes -= size;
        inner.stats.evictions += 1;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn key(tile: u32) -> TileKey {
        TileKey {
            texture: 1,
            ifd: 0,
            tile,
        }
    }

    #[test]
    fn holds_under_the_limit_and_evicts_the_oldest() {
        let cache = TileCache::new(4 * 4 * 3); // three tiles of four floats
        let load = |v: f32| move || Ok::<_, ()>(vec![v; 4]);
        for t in 0..3 {
            cache.get(key(t), load(t as f32)).unwrap();
        }
        cache.get(key(0), load(9.0)).unwrap(); // touch 0: 1 is now the oldest
        assert_eq!(cache.stats().loads, 3);
        let t3 = cache.get(key(3), load(3.0)).unwrap();
        assert_eq!(&t3[..], &[3.0; 4]);
        let s = cache.stats();
        assert!(s.bytes <= 48 && s.peak_bytes <= 48, "{s:?}");
        // 0 was used recently and kept; 1 was evicted first.
        assert_eq!(&cache.get(key(0), load(7.0)).unwrap()[..], &[0.0; 4]);
        assert_eq!(&cache.get(key(1), load(1.5)).unwrap()[..], &[1.5; 4]);
    }

    #[test]
    fn a_limit_below_one_tile_keeps_just_the_tile_in_use() {
        let cache = TileCache::new(1);
        for t in 0..5 {
            let tile = cache
                .get(key(t), || Ok::<_, ()>(vec![t as f32; 8]))
                .unwrap();
            assert_eq!(tile[0], t as f32);
            assert_eq!(cache.stats().bytes, 32);
        }
        assert!(cache.get(key(9), || Err("bad")).is_err());
    }

    #[test]
    fn pinned_bytes_leave_less_room_for_tiles() {
        let cache = TileCache::new(64); // four tiles of four floats
        let load = || Ok::<_, ()>(vec![0.0; 4]);
        for t in 0..4 {
            cache.get(key(t), load).unwrap();
        }
        assert_eq!(cache.stats().bytes, 64);
        cache.pin(32);
        let s = cache.stats();
        assert!(s.bytes + s.pinned_bytes <= 64, "{s:?}");
        for t in 4..10 {
            cache.get(key(t), load).unwrap();
            let s = cache.stats();
            assert!(s.bytes + s.pinned_bytes <= 64, "{s:?}");
        }
        cache.unpin(32);
        assert_eq!(cache.stats().pinned_bytes, 0);
    }
}
