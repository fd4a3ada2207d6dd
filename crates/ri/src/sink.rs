//! The renderer side of the interface: a [`Sink`] receives frames, the frozen options and
//! camera at `WorldBegin`, each primitive with its frozen attributes, and the texture-making
//! requests.
//!
//! Why frozen `Arc`s: the renderer may keep several primitives in flight on other threads
//! (the thesis's MIMD future work), so what it receives must be immutable and shareable;
//! and primitives that arrive with no state change between them share one `Arc`, so a
//! renderer can cache per-attribute work by pointer (`Arc::ptr_eq`).

use std::sync::Arc;

use rib::Location;

use crate::attributes::Attributes;
use crate::options::Options;
use crate::params::ParamList;
use crate::primitive::Primitive;

/// An error the renderer reports back; the context reports it with the request's location.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SinkError(pub String);

impl std::fmt::Display for SinkError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for SinkError {}

/// Which texture-making request (RISpec §8).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TextureKind {
    Texture,
    Bump,
    LatLongEnvironment,
    CubeFaceEnvironment,
    Shadow,
}

/// A `MakeTexture`-family request. `inputs` holds one picture, or six for a cube face
/// environment (px nx py ny pz nz).
#[derive(Clone, Debug, PartialEq)]
pub struct TextureRequest {
    pub kind: TextureKind,
    pub inputs: Vec<String>,
    pub output: String,
    pub swrap: String,
    pub twrap: String,
    pub filter: String,
    pub swidth: f32,
    pub twidth: f32,
    /// Cube-face environments only.
    pub fov: f32,
    pub params: ParamList,
    /// Where the request was made, for resolving its file names.
    pub origin: TextureOrigin,
}

/// Where a texture-making request came from: its location (whose file's directory
/// relative names are resolved against) and the `Option "searchpath" "texture"` in force.
#[derive(Clone, Debug, PartialEq)]
pub struct TextureOrigin {
    pub location: Location,
    pub texture_searchpath: Option<String>,
}

impl Default for TextureOrigin {
    /// A request made through the C-style API: no file, no search path.
    fn default() -> Self {
        TextureOrigin {
            location: Location::api(),
            texture_searchpath: None,
        }
    }
}

/// The renderer. Every method but `primitive` has a default that does nothing.
pub trait Sink {
    fn frame_begin(&mut self, _frame: i32) {}

    /// The world begins: the options are final, `options.world_to_camera` is the camera.
    fn world_begin(&mut self, _options: &Arc<Options>) -> Result<(), SinkError> {
        Ok(())
    }

    /// One primitive, with the attributes (and transform) it is to be rendered with.
    fn primitive(&mut self, prim: &Primitive, attrs: &Arc<Attributes>) -> Result<(), SinkError>;

    /// The world ends: the image is finished and written.
    fn world_end(&mut self) -> Result<(), SinkError> {
        Ok(())
    }

    fn frame_end(&mut self) {}

    fn make_texture(&mut self, request: &TextureRequest) -> Result<(), SinkError> {
        Err(SinkError(format!(
            "this renderer cannot make {:?} maps",
            request.kind
        )))
    }
}

/// One event a [`RecordingSink`] saw.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    FrameBegin(i32),
    WorldBegin(Arc<Options>),
    Primitive(Primitive, Arc<Attributes>),
    WorldEnd,
    FrameEnd,
    MakeTexture(TextureRequest),
}

/// A sink that records what it receives, for tests.
#[derive(Debug, Default)]
pub struct RecordingSink {
    pub events: Vec<Event>,
}

impl RecordingSink {
    pub fn new() -> Self {
        Self::default()
    }

    /// The primitives received, in order.
    pub fn primitives(&self) -> impl Iterator<Item = (&Primitive, &Arc<Attributes>)> {
        self.events.iter().filter_map(|e| match e {
            Event::Primitive(p, a) => Some((p, a)),
            _ => None,
        })
    }
}

impl Sink for RecordingSink {
    fn frame_begin(&mut self, frame: i32) {
        self.events.push(Event::FrameBegin(frame));
    }
    fn world_begin(&mut self, options: &Arc<Options>) -> Result<(), SinkError> {
        self.events.push(Event::WorldBegin(options.clone()));
        Ok(())
    }
    fn primitive(&mut self, prim: &Primitive, attrs: &Arc<Attributes>) -> Result<(), SinkError> {
        self.events
            .push(Event::Primitive(prim.clone(), attrs.clone()));
        Ok(())
    }
    fn world_end(&mut self) -> Result<(), SinkError> {
        self.events.push(Event::WorldEnd);
        Ok(())
    }
    fn frame_end(&mut self) {
        self.events.push(Event::FrameEnd);
    }
    fn make_texture(&mut self, request: &TextureRequest) -> Result<(), SinkError> {
        self.events.push(Event::MakeTexture(request.clone()));
        Ok(())
    }
}
