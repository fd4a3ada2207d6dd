//! # ri — the RenderMan Interface as a Rust API, and its graphics-state machine
//!
//! [`Context`] has one method per RenderMan request (`ctx.sphere(…)`, `ctx.translate(…)`,
//! `ctx.world_begin()`), keeps the options, the attribute and transform stacks, the
//! declarations, the light list, the named coordinate systems and the block structure,
//! and hands each primitive with its frozen [`Attributes`] to a [`Sink`] (the renderer).
//! [`dispatch`] maps a parsed `rib::Request` to its method, so a RIB file and a Rust
//! program drive the very same code.

pub mod counts;
pub mod decl;
pub mod diag;
pub mod params;
pub mod primitive;
pub mod xform;

pub use counts::Counts;
pub use decl::{Class, Declaration, Declarations, Type};
pub use diag::{Diagnostic, Diagnostics, ErrorMode, Severity};
pub use params::{ParamData, ParamList, TypedParam};
pub use primitive::{CurveKind, Geometry, PatchKind, Primitive, SubdivTag, Wrap};

pub mod attributes;
pub mod camera;
pub mod cond;
pub mod context;
mod dispatch;
pub mod options;
pub mod sink;

pub use attributes::{Attributes, Handle, Light, Orientation, Shader};
pub use camera::{CameraError, Spaces};
pub use context::{BasisArg, BlockKind, Context, param};
pub use dispatch::dispatch;
pub use options::Options;
pub use sink::{Event, RecordingSink, Sink, SinkError, TextureKind, TextureOrigin, TextureRequest};
