//! The sampler's `paps::PointShader` for one primitive: the spec's surface globals
//! evaluated for a batch of points, then the primitive's surface shader with its lights
//! (the `shade` crate).
//!
//! Why this adapter: paps hands a shader only (u, v) and raster positions, and `shade`
//! wants the spec's globals in camera space. The geometry ([`PixelQuadric::camera_points`])
//! gives P, Ng (oriented by `Attributes::flip_normals`), dPdu and dPdv; [`PrimVars`] gives
//! Cs, Os, s, t and the user variables; the rest is derived here:
//!
//! - `N = Ng`: a quadric has no interpolated normals, so the shading normal is the
//!   geometric one.
//! - `I = P` in perspective (the eye is camera space's origin); in an orthographic view
//!   every eye ray runs along +z, so `I = (0, 0, Pz)` — the direction the surface adapter
//!   also uses to decide facing, so `faceforward` and the hider agree.
//! - `du`, `dv`: paps does not say how big the piece a point stands for was, so they are
//!   estimated ([`Spacing`]): on the uniform grid the grid step; with the adaptive
//!   samplers the u (v) step that moves `sqrt(ShadingRate)` pixels on screen — the spacing
//!   the shading rate asks for, which the pieces' midpoints meet or beat — found from the
//!   raster-space length of dPdu (dPdv), at most 1.
//!
//! Shaders are built once per distinct surface and light list ([`ShaderCache`]), not per
//! batch, and every batch reuses its thread's scratch buffers (the sampler calls from
//! rayon threads), so shading allocates nothing per point.

use std::cell::RefCell;
use std::collections::HashMap;
use std::sync::Arc;

use glam::{Mat4, Vec3};
use paps::{PointShader, ShadeIn, ShadeOut};
use ri::Attributes;
use shade::{LightShader, PrimVar, ShaderLibrary, ShadingInput, ShadingOutput, SurfaceShader};

use crate::surface::{CameraPoints, PixelQuadric};
use crate::vars::PrimVars;

/// The shaders of one primitive: its surface and its active lights, ready to run.
#[derive(Debug, Clone)]
pub struct PrimShaders {
    pub surface: Arc<dyn SurfaceShader>,
    pub lights: Vec<Arc<dyn LightShader>>,
}

/// How `du` and `dv` are found for a batch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Spacing {
    /// A fixed grid (the uniform sampler): the grid's steps.
    Grid { du: f32, dv: f32 },
    /// Adaptive sampling: points are about `pixels` apart on screen (`sqrt(ShadingRate)`);
    /// `du` is `pixels` over the raster length of dPdu (likewise dv), at most 1.
    Raster {
        pixels: f32,
        raster_from_camera: Mat4,
    },
}

/// The shader of one primitive.
#[derive(Debug)]
pub struct PrimShader<'a> {
    pub geometry: &'a PixelQuadric<'a>,
    pub vars: &'a PrimVars,
    pub shaders: &'a PrimShaders,
    pub spacing: Spacing,
    /// The camera is orthographic: `I` runs along +z rather than from the origin.
    pub orthographic: bool,
    /// Where shading time is added up.
    pub timing: &'a crate::timing::Timing,
}

/// One thread's buffers, kept between batches (and primitives).
#[derive(Debug, Default)]
struct Scratch {
    cam: CameraPoints,
    u: Vec<f32>,
    v: Vec<f32>,
    du: Vec<f32>,
    dv: Vec<f32>,
    s: Vec<f32>,
    t: Vec<f32>,
    /// Component-major RGB.
    cs: Vec<f32>,
    os: Vec<f32>,
    /// Zeros: the x and y of an orthographic `I`.
    zeros: Vec<f32>,
    user: Vec<Vec<f32>>,
}

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// The raster-space length of the camera-space direction `d` at `p` (the derivative of the
/// projection along `d`), 0 where it is undefined.
fn raster_length(m: &Mat4, p: Vec3, d: Vec3) -> f32 {
    let h = *m * p.extend(1.0);
    let dh = *m * d.extend(0.0);
    let w2 = h.w * h.w;
    if !w2.is_normal() {
        return 0.0;
    }
    let dx = (dh.x * h.w - h.x * dh.w) / w2;
    let dy = (dh.y * h.w - h.y * dh.w) / w2;
    let len = (dx * dx + dy * dy).sqrt();
    if len.is_finite() { len } else { 0.0 }
}

/// The parameter step that moves `pixels` on screen, at most 1 (a degenerate direction,
/// such as dPdu at a sphere's pole, moves nothing: the whole range).
fn step(pixels: f32, raster_len: f32) -> f32 {
    if raster_len > 0.0 {
        (pixels / raster_len).min(1.0)
    } else {
        1.0
    }
}

/// The three channels of a component-major RGB variable of `n` points (`Cs` and `Os`
/// always have three components).
fn rgb(x: &[f32], n: usize) -> [&[f32]; 3] {
    [&x[..n], &x[n..2 * n], &x[2 * n..3 * n]]
}

fn v3(a: &[Vec<f32>; 3]) -> [&[f32]; 3] {
    [&a[0], &a[1], &a[2]]
}

impl PrimShader<'_> {
    fn shade_with(&self, s: &mut Scratch, input: ShadeIn<'_>, out: ShadeOut<'_>) {
        let n = input.u.len().min(input.v.len());
        if n == 0 {
            return;
        }
        let (u64s, v64s) = (&input.u[..n], &input.v[..n]);
        self.geometry.camera_points(u64s, v64s, &mut s.cam);
        if s.cam.p[0].len() != n {
            // The geometry evaluated a different count: nothing consistent to shade, and
            // paps's zeroed output (black, transparent) stands.
            return;
        }
        s.u.clear();
        s.u.extend(u64s.iter().map(|&x| x as f32));
        s.v.clear();
        s.v.extend(v64s.iter().map(|&x| x as f32));
        self.fill_spacing(s, n);
        let vars = self.vars;
        vars.cs.eval(&s.u, &s.v, &mut s.cs);
        vars.os.eval(&s.u, &s.v, &mut s.os);
        vars.s.eval(&s.u, &s.v, &mut s.s);
        vars.t.eval(&s.u, &s.v, &mut s.t);
        if s.user.len() < vars.user.len() {
            s.user.resize_with(vars.user.len(), Vec::new);
        }
        for (var, buf) in vars.user.iter().zip(&mut s.user) {
            var.eval(&s.u, &s.v, buf);
        }
        if self.orthographic {
            s.zeros.clear();
            s.zeros.resize(n, 0.0);
        }
        let s = &*s;
        let user: Vec<PrimVar<'_>> = vars
            .user
            .iter()
            .zip(&s.user)
            .map(|(var, data)| PrimVar {
                name: &var.name,
                ty: var.ty,
                components: var.components,
                data,
            })
            .collect();
        let p = v3(&s.cam.p);
        let i = if self.orthographic {
            [&s.zeros[..], &s.zeros[..], p[2]]
        } else {
            p
        };
        let shading = ShadingInput {
            p,
            n: v3(&s.cam.n),
            ng: v3(&s.cam.n),
            i,
            dpdu: v3(&s.cam.dpdu),
            dpdv: v3(&s.cam.dpdv),
            u: &s.u,
            v: &s.v,
            du: &s.du,
            dv: &s.dv,
            s: &s.s,
            t: &s.t,
            cs: rgb(&s.cs, n),
            os: rgb(&s.os, n),
            user: &user,
        };
        let ShadeOut { colour, opacity } = out;
        let mut result = ShadingOutput {
            ci: colour,
            oi: opacity,
        };
        let checked = shade::shade(
            &*self.shaders.surface,
            &shading,
            &self.shaders.lights,
            &mut result,
        );
        // Every slice above has n values by construction; a mismatch would be a bug here,
        // and leaves the batch black and transparent rather than panicking in release.
        debug_assert!(checked.is_ok(), "{checked:?}");
    }

    fn fill_spacing(&self, s: &mut Scratch, n: usize) {
        s.du.clear();
        s.dv.clear();
        match self.spacing {
            Spacing::Grid { du, dv } => {
                s.du.resize(n, du);
                s.dv.resize(n, dv);
            }
            Spacing::Raster {
                pixels,
                raster_from_camera,
            } => {
                let c = &s.cam;
                for k in 0..n {
                    let p = Vec3::new(c.p[0][k], c.p[1][k], c.p[2][k]);
                    let du = Vec3::new(c.dpdu[0][k], c.dpdu[1][k], c.dpdu[2][k]);
                    let dv = Vec3::new(c.dpdv[0][k], c.dpdv[1][k], c.dpdv[2][k]);
                    s.du.push(step(pixels, raster_length(&raster_from_camera, p, du)));
                    s.dv.push(step(pixels, raster_length(&raster_from_camera, p, dv)));
                }
            }
        }
    }
}

impl PointShader for PrimShader<'_> {
    fn shade(&self, input: ShadeIn<'_>, out: ShadeOut<'_>) {
        self.timing.time(crate::timing::Part::Shading, || {
            SCRATCH.with(|cell| match cell.try_borrow_mut() {
                Ok(mut scratch) => self.shade_with(&mut scratch, input, out),
                // Re-entered on this thread (a shader that waits on rayon work can be
                // handed another batch meanwhile): this batch gets buffers of its own.
                Err(_) => self.shade_with(&mut Scratch::default(), input, out),
            })
        });
    }
}

/// What decides a primitive's shaders: its `Surface` and its active lights, by identity.
/// The graphics state shares one `Arc` per `Surface` or `LightSource` request among every
/// attribute set that inherits it, so the key tells apart exactly the requests.
#[derive(Debug, PartialEq, Eq, Hash)]
struct Key {
    surface: usize,
    lights: Vec<usize>,
}

/// A cache entry: the built shaders, and the requests they were built from, held so that
/// their addresses (the key) cannot be reused while the cache lives.
#[derive(Debug)]
struct Entry {
    _surface: Option<Arc<ri::Shader>>,
    _lights: Vec<Arc<ri::Light>>,
    shaders: Arc<PrimShaders>,
}

/// The shaders of one render: the [`ShaderLibrary`] (textures read once, warnings given
/// once) and the shaders built from it.
///
/// Lookups go by pointer: first the last primitive's `Arc<Attributes>` (consecutive
/// primitives usually share it), then the surface and light requests themselves, so ten
/// thousand spheres that differ only in their transform still build their shaders once.
/// The cache grows with the number of `Surface` requests in the world, not with the number
/// of primitives.
#[derive(Debug)]
pub struct ShaderCache {
    library: ShaderLibrary,
    last: Option<(Arc<Attributes>, Arc<PrimShaders>)>,
    built: HashMap<Key, Entry>,
}

impl ShaderCache {
    pub fn new(library: ShaderLibrary) -> ShaderCache {
        ShaderCache {
            library,
            last: None,
            built: HashMap::new(),
        }
    }

    pub fn library(&self) -> &ShaderLibrary {
        &self.library
    }

    /// Number of distinct shader sets built so far.
    pub fn len(&self) -> usize {
        self.built.len()
    }

    pub fn is_empty(&self) -> bool {
        self.built.is_empty()
    }

    /// The shaders for a primitive under `attrs`; problems found while building them
    /// (unknown shader or parameter, missing texture) go to `warn`, each once per render.
    pub fn get(
        &mut self,
        attrs: &Arc<Attributes>,
        warn: &mut dyn FnMut(String),
    ) -> Arc<PrimShaders> {
        if let Some((a, s)) = &self.last
            && Arc::ptr_eq(a, attrs)
        {
            return s.clone();
        }
        let key = Key {
            surface: attrs
                .surface
                .as_ref()
                .map_or(0, |s| Arc::as_ptr(s) as usize),
            lights: attrs
                .lights
                .iter()
                .map(|l| Arc::as_ptr(l) as usize)
                .collect(),
        };
        let library = &self.library;
        let shaders = self
            .built
            .entry(key)
            .or_insert_with(|| Entry {
                _surface: attrs.surface.clone(),
                _lights: attrs.lights.clone(),
                shaders: Arc::new(PrimShaders {
                    surface: library.surface(attrs.surface.as_deref(), warn),
                    lights: library.lights(&attrs.lights, warn),
                }),
            })
            .shaders
            .clone();
        self.last = Some((attrs.clone(), shaders.clone()));
        shaders
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn raster_length_of_a_perspective_projection() {
        // x' = 100 x / z: at (1, 0, 2) moving along x, dx'/dx = 100 / 2 = 50; along z,
        // dx'/dz = −100 x / z² = −25.
        let m = Mat4::from_cols_array(&[
            100.0, 0.0, 0.0, 0.0, //
            0.0, 100.0, 0.0, 0.0, //
            0.0, 0.0, 1.0, 1.0, //
            0.0, 0.0, 0.0, 0.0,
        ]);
        let p = Vec3::new(1.0, 0.0, 2.0);
        assert!((raster_length(&m, p, Vec3::X) - 50.0).abs() < 1e-4);
        assert!((raster_length(&m, p, Vec3::Z) - 25.0).abs() < 1e-4);
        // A point in the eye plane has no projection.
        assert_eq!(raster_length(&m, Vec3::new(1.0, 0.0, 0.0), Vec3::X), 0.0);
    }

    #[test]
    fn step_is_the_parameter_distance_of_the_pixel_spacing() {
        assert_eq!(step(1.0, 50.0), 0.02);
        assert_eq!(step(2.0, 1.0), 1.0);
        assert_eq!(step(1.0, 0.0), 1.0);
    }

    fn attrs_with(surface: Option<Arc<ri::Shader>>) -> Arc<Attributes> {
        Arc::new(Attributes {
            surface,
            ..Attributes::default()
        })
    }

    fn shader(name: &str) -> Arc<ri::Shader> {
        Arc::new(ri::Shader {
            name: name.into(),
            params: ri::ParamList::default(),
            to_camera: glam::DMat4::IDENTITY,
        })
    }

    #[test]
    fn shaders_are_built_once_per_surface_request() {
        let mut cache = ShaderCache::new(ShaderLibrary::default());
        let mut warnings = Vec::new();
        let mut warn = |m: String| warnings.push(m);
        let matte = shader("matte");
        let a = attrs_with(Some(matte.clone()));
        // Another attribute set (another transform, say) sharing the Surface request.
        let b = attrs_with(Some(matte));
        let first = cache.get(&a, &mut warn);
        let again = cache.get(&a, &mut warn);
        let shared = cache.get(&b, &mut warn);
        assert!(Arc::ptr_eq(&first, &again) && Arc::ptr_eq(&first, &shared));
        assert_eq!(first.surface.name(), "matte");
        assert_eq!(cache.len(), 1);
        // A new request of the same name is built anew; no Surface is the default surface.
        let c = attrs_with(Some(shader("matte")));
        assert!(!Arc::ptr_eq(&first, &cache.get(&c, &mut warn)));
        assert_eq!(
            cache.get(&attrs_with(None), &mut warn).surface.name(),
            "defaultsurface"
        );
        assert_eq!(cache.len(), 3);
        assert!(warnings.is_empty(), "{warnings:?}");
    }

    #[test]
    fn an_unknown_surface_warns_once_and_is_the_default() {
        let mut cache = ShaderCache::new(ShaderLibrary::default());
        let mut warnings = Vec::new();
        let mut warn = |m: String| warnings.push(m);
        for _ in 0..3 {
            let s = cache.get(&attrs_with(Some(shader("nosuch"))), &mut warn);
            assert_eq!(s.surface.name(), "defaultsurface");
        }
        assert_eq!(warnings.len(), 1, "{warnings:?}");
        assert!(warnings[0].contains("nosuch"));
    }
}
