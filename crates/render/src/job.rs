//! One primitive, start to finish: the thesis's Steps 0–7 for a single object image.
//!
//! A job owns everything it needs (the quadric, its variables, its frozen attributes), so
//! jobs can run on any thread; its result is the finalized layer, which the renderer
//! composites in stream order.

use std::sync::Arc;

use film::{
    CoverageBatch, FilmError, Layer, ObjectImage, PixelFilter, PixelRect, PointBatch, Sides,
};
use geom::{Camera, Quadric};
use paps::{Bound3, PixelOut, PixelSpaceSurface, PointSink, SentBatch, UniformGrid, UvRect};
use ri::Attributes;
use rib::Location;

use crate::sampler::Sampler;
use crate::shading::{DisplacedSurface, PrimShader, PrimShaders, Spacing};
use crate::surface::PixelQuadric;
use crate::timing::{Part, Timing};
use crate::vars::PrimVars;

/// What a job needs of the frame.
#[derive(Debug)]
pub(crate) struct FrameSetup {
    pub camera: Camera,
    /// The crop window's first pixel in the full raster.
    pub origin: (u32, u32),
    /// The crop window's size: the scene image's pixels.
    pub size: (u32, u32),
    pub filter: Arc<PixelFilter>,
    pub pixel_samples: (f64, f64),
    /// Where the frame's time goes (see [`crate::timing`]).
    pub timing: Arc<Timing>,
}

/// One primitive to render.
#[derive(Debug)]
pub(crate) struct Job {
    pub index: usize,
    pub request: &'static str,
    pub location: Location,
    pub quadric: Quadric,
    pub vars: PrimVars,
    /// The surface and lights, built once per distinct set ([`crate::shading::ShaderCache`]).
    pub shaders: Arc<PrimShaders>,
    pub attrs: Arc<Attributes>,
    pub sampler: Sampler,
    /// `Attribute "displacementbound"` in camera space, when a displacement shader is
    /// set: the sampler then sees the displaced surface.
    pub displacement_bound: Option<f32>,
}

/// A job's outcome.
#[derive(Debug)]
pub(crate) struct Done {
    pub layer: Option<Layer>,
    pub stats: paps::Stats,
}

/// The object image as the sampler's sink: points and coverage go straight to film.
struct ImageSink<'a> {
    image: &'a mut ObjectImage,
    error: Option<FilmError>,
    timing: &'a Timing,
}

impl PointSink for ImageSink<'_> {
    fn receive(&mut self, batch: &SentBatch) {
        self.receive_all(std::slice::from_ref(batch));
    }

    /// One film send for all the batches a sampler step produced, so that film can split
    /// it across threads (the image is the same as sending them one by one).
    fn receive_all(&mut self, batches: &[SentBatch]) {
        // paps sends each leaf's boundary polygon with the vertex count film expects.
        const _: () = assert!(paps::POLY_VERTICES == film::COVERAGE_VERTICES);
        let points: Vec<PointBatch<'_>> = batches
            .iter()
            .map(|b| {
                let p = &b.points;
                PointBatch {
                    x: &p.x,
                    y: &p.y,
                    z: &p.z,
                    color: [&p.colour[0], &p.colour[1], &p.colour[2]],
                    opacity: [&p.opacity[0], &p.opacity[1], &p.opacity[2]],
                    front: &p.front,
                }
            })
            .collect();
        let coverage: Vec<CoverageBatch<'_>> = batches
            .iter()
            .map(|b| {
                let c = &b.coverage;
                CoverageBatch {
                    poly_x: &c.poly_x,
                    poly_y: &c.poly_y,
                    z: &c.z,
                    front: &c.front,
                }
            })
            .collect();
        let image = &mut *self.image;
        let r = self.timing.time(Part::Filtering, || {
            image
                .send_all(&points)
                .and_then(|_| image.send_coverage_all(&coverage))
        });
        if let Err(e) = r {
            self.error.get_or_insert(e);
        }
    }
}

/// The surface as the sampler sees it, its mapping and bounding timed as
/// [`Part::Mapping`].
struct TimedSurface<'a, S> {
    inner: &'a S,
    timing: &'a Timing,
}

impl<S: PixelSpaceSurface> PixelSpaceSurface for TimedSurface<'_, S> {
    fn map(&self, u: &[f64], v: &[f64], out: PixelOut<'_>) {
        self.timing
            .time(Part::Mapping, || self.inner.map(u, v, out));
    }

    fn bound(&self, rect: UvRect) -> Bound3 {
        self.timing.time(Part::Mapping, || self.inner.bound(rect))
    }
}

impl Job {
    /// Runs this job's sampler over `surface` (its mapping timed).
    fn sample(
        &self,
        surface: &impl PixelSpaceSurface,
        shader: &PrimShader<'_>,
        sink: &mut ImageSink<'_>,
        opts: &paps::Options,
        timing: &Timing,
    ) -> Result<paps::Stats, String> {
        let timed = TimedSurface {
            inner: surface,
            timing,
        };
        match self.sampler {
            Sampler::Uniform { points } => {
                paps::sample_uniform(&timed, shader, sink, UniformGrid::with_count(points), opts)
            }
            _ => paps::sample(&timed, shader, sink, opts),
        }
        .map_err(|e| e.to_string())
    }

    pub(crate) fn run(&self, frame: &FrameSetup) -> Result<Done, String> {
        let a = &self.attrs;
        let surface = PixelQuadric::new(
            &self.quadric,
            a.object_to_camera,
            a.flip_normals(),
            &frame.camera,
            frame.origin,
        )
        .with_view_margin(frame.filter.radius().0.max(frame.filter.radius().1) + 1.0);
        let (hx, hy) = frame.filter.radius();
        let opts = paps::Options {
            shading_rate: f64::from(a.shading_rate),
            pixel_samples: frame.pixel_samples,
            frame: frame.size,
            filter_margin: hx.max(hy),
            mode: match self.sampler {
                Sampler::FourWay => paps::SplitMode::FourWay,
                _ => paps::SplitMode::Optimised,
            },
            one_sided: a.sides == 1,
            ..paps::Options::default()
        };
        let displaced = self
            .displacement_bound
            .filter(|b| *b > 0.0 && self.shaders.displacement.is_some());
        let whole = surface.bound_grown(
            UvRect {
                u0: 0.0,
                u1: 1.0,
                v0: 0.0,
                v1: 1.0,
            },
            displaced.unwrap_or(0.0),
        );
        if !opts.may_be_visible(&whole) {
            return Ok(Done {
                layer: None,
                stats: paps::Stats {
                    shading_rate: opts.shading_rate,
                    ..paps::Stats::default()
                },
            });
        }
        // The object image covers the primitive's box, clipped to the frame grown by the
        // filter (a box through the eye plane is unbounded: it becomes the whole frame).
        let (w, h) = (frame.size.0 as f32, frame.size.1 as f32);
        let clampx = |x: f32| x.clamp(-hx - 1.0, w + hx + 1.0);
        let clampy = |y: f32| y.clamp(-hy - 1.0, h + hy + 1.0);
        let bounds = [
            clampx(whole.min[0]),
            clampy(whole.min[1]),
            clampx(whole.max[0]),
            clampy(whole.max[1]),
        ];
        let sides = if a.sides == 1 { Sides::One } else { Sides::Two };
        let spp = (frame.pixel_samples.0 * frame.pixel_samples.1) as f32;
        let mut image = ObjectImage::new(
            bounds,
            PixelRect::frame(frame.size.0, frame.size.1),
            frame.filter.clone(),
            sides,
            spp,
        )
        .map_err(|e| e.to_string())?;
        let spacing = match self.sampler {
            Sampler::Uniform { points } => {
                let g = UniformGrid::with_count(points);
                Spacing::Grid {
                    du: 1.0 / (g.nu.max(2) - 1) as f32,
                    dv: 1.0 / (g.nv.max(2) - 1) as f32,
                }
            }
            _ => Spacing::Raster {
                pixels: opts.shading_rate.sqrt() as f32,
                raster_from_camera: frame.camera.raster_from_camera(),
            },
        };
        let shader = PrimShader {
            geometry: &surface,
            vars: &self.vars,
            shaders: &self.shaders,
            spacing,
            orthographic: matches!(frame.camera.projection(), geom::Projection::Orthographic),
            clipping: [
                frame.camera.camera_depth(0.0),
                frame.camera.camera_depth(1.0),
            ],
            texture_coordinates: a.texture_coordinates,
            timing: &frame.timing,
        };
        let mut sink = ImageSink {
            image: &mut image,
            error: None,
            timing: &frame.timing,
        };
        let stats = match displaced {
            Some(bound) => {
                let displaced = DisplacedSurface {
                    shader: &shader,
                    bound,
                };
                self.sample(&displaced, &shader, &mut sink, &opts, &frame.timing)
            }
            None => self.sample(&surface, &shader, &mut sink, &opts, &frame.timing),
        }?;
        if let Some(e) = sink.error {
            return Err(e.to_string());
        }
        Ok(Done {
            layer: frame.timing.time(Part::Filtering, || image.finalize()),
            stats,
        })
    }
}
