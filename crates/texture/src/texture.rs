//! A loaded texture: its MIP levels, wrap modes and kind, and texel access.
//!
//! A texture's levels live in one of two places. A stipple texture file (what
//! `MakeTexture` writes) stays on disk and its tiles come through the shared
//! [`TileCache`], so the memory limit holds however many maps a scene uses. Any other
//! image (a plain TIFF, PNG, EXR or JPEG named directly) is read whole and given its
//! pyramid at load, held in memory for the render: it has no tiles to load piecemeal, and
//! reading it again on every eviction would cost far more than it saves. Its bytes are
//! *pinned* in the tile cache ([`Texture::pinned_in`]), so they count against the memory
//! limit and texture files' tiles get the rest. Scenes with big maps should `MakeTexture`
//! them, as with any RenderMan renderer.
//!
//! Texel access goes through a [`Fetcher`], which remembers the last few tiles it used so
//! that a batch's neighbouring lookups do not take the cache's lock per texel.

use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::cache::{TileCache, TileKey};
use crate::file::{LevelInfo, TextureFile};
use crate::image::Image;
use crate::meta::{Kind, Meta};
use crate::mip::{MipSpec, build_pyramid, level_sizes};
use crate::wrap::Wrap;

#[derive(Debug)]
enum Storage {
    /// Planes × levels of images.
    Memory(Vec<Vec<Image>>),
    File {
        file: Box<TextureFile>,
        cache: Arc<TileCache>,
    },
}

/// A texture or environment map ready for lookups. Shared between threads as
/// `Arc<Texture>`; lookups take `&self`.
#[derive(Debug)]
pub struct Texture {
    id: u64,
    meta: Meta,
    channels: usize,
    sizes: Vec<(usize, usize)>,
    storage: Storage,
    /// Tiles that failed to read (after the file was opened): they read as black.
    tile_errors: AtomicU64,
    /// The cache this texture's in-memory levels are counted in (see [`Texture::pinned_in`]).
    pinned: Option<(Arc<TileCache>, usize)>,
}

impl Drop for Texture {
    /// Gives back what the texture counted in its cache: its pinned bytes or its tiles.
    fn drop(&mut self) {
        if let Some((cache, bytes)) = &self.pinned {
            cache.unpin(*bytes);
        }
        if let Storage::File { cache, .. } = &self.storage {
            cache.forget(self.id);
        }
    }
}

fn next_id() -> u64 {
    static NEXT: AtomicU64 = AtomicU64::new(1);
    NEXT.fetch_add(1, Ordering::Relaxed)
}

impl Texture {
    /// A texture from an image in memory, its pyramid built with `spec`.
    pub fn from_image(image: &Image, spec: &MipSpec) -> Texture {
        let levels = build_pyramid(image, spec);
        Texture::from_planes(vec![levels], Kind::Texture, spec)
    }

    /// A texture of ready-made pyramids (one plane, or six cube faces).
    pub(crate) fn from_planes(planes: Vec<Vec<Image>>, kind: Kind, spec: &MipSpec) -> Texture {
        let first = &planes[0][0];
        let sizes = level_sizes(first.width(), first.height());
        Texture {
            id: next_id(),
            meta: Meta {
                kind,
                swrap: spec.swrap,
                twrap: spec.twrap,
                filter: spec.filter,
                swidth: spec.swidth,
                twidth: spec.twidth,
                planes: planes.len(),
                levels: sizes.len(),
            },
            channels: first.channels(),
            sizes,
            storage: Storage::Memory(planes),
            tile_errors: AtomicU64::new(0),
            pinned: None,
        }
    }

    /// A texture whose tiles come from `file` through `cache`.
    pub fn from_file(file: TextureFile, cache: Arc<TileCache>) -> Texture {
        let meta = *file.meta();
        let sizes = file.levels()[..meta.levels]
            .iter()
            .map(|l: &LevelInfo| (l.width, l.height))
            .collect();
        Texture {
            id: next_id(),
            meta,
            channels: file.channels(),
            sizes,
            storage: Storage::File {
                file: Box::new(file),
                cache,
            },
            tile_errors: AtomicU64::new(0),
            pinned: None,
        }
    }

    /// This in-memory texture, its levels' bytes counted against `cache`'s limit for as
    /// long as it lives. (A texture file's tiles are counted by the cache itself.)
    pub fn pinned_in(mut self, cache: Arc<TileCache>) -> Texture {
        if let Storage::Memory(planes) = &self.storage {
            let bytes = planes.iter().flatten().map(Image::bytes).sum();
            cache.pin(bytes);
            self.pinned = Some((cache, bytes));
        }
        self
    }

    /// Bytes of texels this texture holds in memory (0 for a texture file's, whose tiles
    /// are in the cache).
    pub fn resident_bytes(&self) -> usize {
        match &self.storage {
            Storage::Memory(planes) => planes.iter().flatten().map(Image::bytes).sum(),
            Storage::File { .. } => 0,
        }
    }

    /// A `1 × 1` texture of one colour (its length gives the channel count, 1 to 4).
    pub fn constant(value: &[f32]) -> Option<Texture> {
        Image::filled(1, 1, value).map(|img| Texture::from_image(&img, &MipSpec::default()))
    }

    /// One black RGB texel: what a missing texture shades as (issue 4: "a missing
    /// texture warns once and shades black").
    pub fn black() -> Texture {
        Texture::from_image(
            &Image::filled(1, 1, &[0.0; 3]).expect("a 1×1 RGB image is valid"),
            &MipSpec::default(),
        )
    }

    pub fn meta(&self) -> &Meta {
        &self.meta
    }

    pub fn kind(&self) -> Kind {
        self.meta.kind
    }

    pub fn channels(&self) -> usize {
        self.channels
    }

    /// The finest level's size.
    pub fn width(&self) -> usize {
        self.sizes[0].0
    }

    pub fn height(&self) -> usize {
        self.sizes[0].1
    }

    /// The size of every level, finest first.
    pub fn level_sizes(&self) -> &[(usize, usize)] {
        &self.sizes
    }

    pub fn swrap(&self) -> Wrap {
        self.meta.swrap
    }

    pub fn twrap(&self) -> Wrap {
        self.meta.twrap
    }

    /// Whether its tiles come from a file through the tile cache.
    pub fn is_tiled(&self) -> bool {
        matches!(self.storage, Storage::File { .. })
    }

    /// Tiles that could not be read during lookups (and so read as black).
    pub fn tile_errors(&self) -> u64 {
        self.tile_errors.load(Ordering::Relaxed)
    }

    /// A texel fetcher for one batch of lookups.
    pub(crate) fn fetcher(&self) -> Fetcher<'_> {
        Fetcher {
            tex: self,
            recent: Default::default(),
            next: 0,
        }
    }

    /// Texel `(i, j)` (column, row) of one level of plane 0, wrapped by the texture's
    /// modes; channel values past the texture's count, and a level past the coarsest, are
    /// 0. For tests and tools.
    pub fn texel(&self, level: usize, i: i64, j: i64) -> [f32; 4] {
        let mut out = [0.0; 4];
        if level < self.sizes.len() {
            self.fetcher().texel(0, level, i, j, 1.0, &mut out);
        }
        out
    }
}

const RECENT: usize = 4;

/// Texel access for one batch: remembers the last few tiles it used.
pub(crate) struct Fetcher<'a> {
    tex: &'a Texture,
    recent: [Option<(TileKey, Arc<[f32]>)>; RECENT],
    next: usize,
}

impl Fetcher<'_> {
    /// The texture's finest level size.
    pub(crate) fn size(&self) -> (usize, usize) {
        self.tex.sizes[0]
    }

    /// Adds `weight ×` texel `(i, j)` of `level` of `plane` to `acc`, the indices wrapped by
    /// the texture's modes (a black-wrapped index adds nothing).
    pub(crate) fn texel(
        &mut self,
        plane: usize,
        level: usize,
        i: i64,
        j: i64,
        weight: f32,
        acc: &mut [f32; 4],
    ) {
        let tex = self.tex;
        let (w, h) = tex.sizes[level];
        let (Some(x), Some(y)) = (tex.meta.swrap.index(i, w), tex.meta.twrap.index(j, h)) else {
            return;
        };
        let c = tex.channels;
        match &tex.storage {
            Storage::Memory(planes) => {
                let image = &planes[plane][level];
                let k0 = (y * image.width() + x) * c;
                if let Some(px) = image.data().get(k0..k0 + c) {
                    for k in 0..c {
                        acc[k] += weight * px[k];
                    }
                }
            }
            Storage::File { file, cache } => {
                let ifd = plane * tex.meta.levels + level;
                let info = file.levels()[ifd];
                let (tx, ty) = (x / info.tile_width, y / info.tile_height);
                let tile_index = ty * info.tiles_across() + tx;
                let key = TileKey {
                    texture: tex.id,
                    ifd: ifd as u32,
                    tile: tile_index as u32,
                };
                let Some(tile) = self.tile(key, file, cache) else {
                    return;
                };
                let tw = info.tile_width.min(info.width - tx * info.tile_width);
                let k0 = ((y - ty * info.tile_height) * tw + (x - tx * info.tile_width)) * c;
                if let Some(px) = tile.get(k0..k0 + c) {
                    for k in 0..c {
                        acc[k] += weight * px[k];
                    }
                }
            }
        }
    }

    fn tile(&mut self, key: TileKey, file: &TextureFile, cache: &TileCache) -> Option<Arc<[f32]>> {
        if let Some((_, t)) = self.recent.iter().flatten().find(|(k, _)| *k == key) {
            return Some(t.clone());
        }
        let loaded = cache.get(key, || file.read_tile(key.ifd as usize, key.tile as usize));
        match loaded {
            Ok(t) => {
                self.recent[self.next] = Some((key, t.clone()));
                self.next = (self.next + 1) % RECENT;
                Some(t)
            }
            Err(_) => {
                self.tex.tile_errors.fetch_add(1, Ordering::Relaxed);
                None
            }
        }
    }

    /// The bilinear sum at level coordinates `(x, y)` (texel centres at half-integers),
    /// times `weight`, added to `acc`.
    pub(crate) fn bilinear(
        &mut self,
        plane: usize,
        level: usize,
        x: f32,
        y: f32,
        weight: f32,
        acc: &mut [f32; 4],
    ) {
        let (x, y) = (x - 0.5, y - 0.5);
        let (fx, fy) = (x.floor(), y.floor());
        let (ax, ay) = (x - fx, y - fy);
        let (i, j) = (fx as i64, fy as i64);
        self.texel(plane, level, i, j, weight * (1.0 - ax) * (1.0 - ay), acc);
        self.texel(plane, level, i + 1, j, weight * ax * (1.0 - ay), acc);
        self.texel(plane, level, i, j + 1, weight * (1.0 - ax) * ay, acc);
        self.texel(plane, level, i + 1, j + 1, weight * ax * ay, acc);
    }

    /// Trilinear: bilinear at the two levels around `lod` (level-0 texels per texel,
    /// log 2), blended. `(s, t)` in texture coordinates.
    pub(crate) fn trilinear(
        &mut self,
        plane: usize,
        s: f32,
        t: f32,
        lod: f32,
        weight: f32,
        acc: &mut [f32; 4],
    ) {
        let (s, t) = (tame(s, self.tex.meta.swrap), tame(t, self.tex.meta.twrap));
        let top = (self.tex.sizes.len() - 1) as f32;
        let lod = lod.clamp(0.0, top);
        let l0 = lod.floor() as usize;
        let f = lod - l0 as f32;
        let mut at = |level: usize, w: f32, acc: &mut [f32; 4]| {
            let (lw, lh) = self.tex.sizes[level];
            self.bilinear(plane, level, s * lw as f32, t * lh as f32, w, acc);
        };
        at(l0, weight * (1.0 - f), acc);
        if f > 0.0 {
            at(l0 + 1, weight * f, acc);
        }
    }
}

/// A coordinate brought near [0, 1] without changing what it reads: periodic ones wrapped
/// (in f64, so huge values keep their fraction), others clamped to [−1, 2], where clamp
/// and black are already constant. Keeps texel indices far from integer overflow.
fn tame(x: f32, wrap: Wrap) -> f32 {
    if !x.is_finite() {
        return 0.0;
    }
    match wrap {
        Wrap::Periodic => (x as f64).rem_euclid(1.0) as f32,
        Wrap::Clamp | Wrap::Black => x.clamp(-1.0, 2.0),
    }
}
