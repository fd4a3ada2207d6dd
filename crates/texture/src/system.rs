//! The texture system of a render: names resolved through the search path, each texture
//! loaded once and shared by every thread, tiles under one memory limit.
//!
//! A name maps to a `OnceLock` cell: the first thread to ask loads it while later askers
//! of the *same* name wait for that load (and get `first_time == false`), and askers of
//! other names are not held up — the map's lock is only held to find or add the cell.
//! A failure is kept like a success, so a missing map is searched for once and reported
//! once, by whichever caller got `first_time == true`.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex, OnceLock};

use crate::cache::{CacheStats, DEFAULT_LIMIT, TileCache};
use crate::error::{Result, TextureError};
use crate::file::TextureFile;
use crate::mip::MipSpec;
use crate::read::read_image;
use crate::texture::Texture;

/// Where textures are looked for: the current directory, then `dirs` in order.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct TextureSearch {
    /// Directories after the current one, in order.
    pub dirs: Vec<PathBuf>,
}

/// The suffixes tried after the bare name.
const SUFFIXES: [&str; 4] = ["", ".tif", ".tiff", ".tx"];

impl TextureSearch {
    /// The search of a render: the RIB file's directory (if reading one), then the
    /// `:`-separated `Option "searchpath" "texture"` (if set; the RI layer has expanded its
    /// `&` and `@`).
    pub fn new(rib_dir: Option<&Path>, searchpath: Option<&str>) -> TextureSearch {
        let mut dirs: Vec<PathBuf> = rib_dir.map(Path::to_path_buf).into_iter().collect();
        if let Some(sp) = searchpath {
            dirs.extend(sp.split(':').filter(|e| !e.is_empty()).map(PathBuf::from));
        }
        TextureSearch { dirs }
    }

    /// Every path tried for `name`, in order: as given and with `.tif`, `.tiff`, `.tx`, in
    /// the current directory and then each search directory. An absolute name is tried
    /// only as itself (with the suffixes).
    pub fn candidates(&self, name: &str) -> Vec<PathBuf> {
        let with_suffixes = |base: &Path| -> Vec<PathBuf> {
            SUFFIXES
                .iter()
                .map(|s| {
                    let mut p = base.as_os_str().to_owned();
                    p.push(s);
                    PathBuf::from(p)
                })
                .collect()
        };
        let path = Path::new(name);
        if path.is_absolute() {
            return with_suffixes(path);
        }
        std::iter::once(PathBuf::new())
            .chain(self.dirs.iter().cloned())
            .flat_map(|d| with_suffixes(&d.join(path)))
            .collect()
    }

    /// The first candidate that is a file.
    pub fn resolve(&self, name: &str) -> Option<PathBuf> {
        self.candidates(name).into_iter().find(|p| p.is_file())
    }

    /// The directories searched, for messages.
    pub fn describe(&self) -> String {
        std::iter::once(".".to_owned())
            .chain(self.dirs.iter().map(|d| d.display().to_string()))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

/// A name's outcome: the texture, or why there is none.
pub type Lookup = std::result::Result<Arc<Texture>, Arc<TextureError>>;

/// The textures of one render.
#[derive(Debug)]
pub struct TextureSystem {
    search: TextureSearch,
    cache: Arc<TileCache>,
    names: Mutex<HashMap<String, Arc<OnceLock<Lookup>>>>,
}

impl Default for TextureSystem {
    fn default() -> TextureSystem {
        TextureSystem::new(TextureSearch::default())
    }
}

impl TextureSystem {
    /// A system finding textures through `search`, with the default memory limit.
    pub fn new(search: TextureSearch) -> TextureSystem {
        TextureSystem {
            search,
            cache: Arc::new(TileCache::new(DEFAULT_LIMIT)),
            names: Mutex::new(HashMap::new()),
        }
    }

    pub fn search(&self) -> &TextureSearch {
        &self.search
    }

    /// Sets the tile memory limit from `Option "limits" "texturememory"` (kilobytes).
    pub fn set_memory_limit_kb(&self, kb: usize) {
        self.cache.set_limit(kb.saturating_mul(1024));
    }

    /// The tile cache's counts.
    pub fn cache_stats(&self) -> CacheStats {
        self.cache.stats()
    }

    /// The texture called `name`, and whether this call is the one that loaded (or failed
    /// to load) it — so that a failure is reported once.
    pub fn get(&self, name: &str) -> (Lookup, bool) {
        let cell = {
            let mut names = self.names.lock().unwrap_or_else(|e| e.into_inner());
            names.entry(name.to_owned()).or_default().clone()
        };
        let mut first = false;
        let found = cell.get_or_init(|| {
            first = true;
            match self.search.resolve(name) {
                Some(path) => self.open(&path).map(Arc::new).map_err(Arc::new),
                None => Err(Arc::new(TextureError::NotFound {
                    name: name.to_owned(),
                    searched: self.search.describe(),
                })),
            }
        });
        (found.clone(), first)
    }

    /// Loads the file at `path`: a stipple texture file through the tile cache, any other
    /// image whole, with a periodic box-filtered pyramid built now and its bytes counted
    /// (pinned) against the memory limit, so the tiles of texture files get what is left.
    pub fn open(&self, path: &Path) -> Result<Texture> {
        match TextureFile::open(path)? {
            Some(file) => Ok(Texture::from_file(file, self.cache.clone())),
            None => Ok(Texture::from_image(&read_image(path)?, &MipSpec::default())
                .pinned_in(self.cache.clone())),
        }
    }

    /// Number of names asked for so far (found or not).
    pub fn len(&self) -> usize {
        self.names.lock().unwrap_or_else(|e| e.into_inner()).len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
