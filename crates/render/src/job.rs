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
use paps::{
    Bound3, PixelOut, PixelSpaceSurface, PointShader, PointSink, SentBatch, SentPoints,
    UniformGrid, UvRect,
};
use ri::Attributes;
use rib::Location;

use crate::parts;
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
    /// The part of the primitive being sampled, when it is sampled in parts: points on
    /// its far edges that belong to a neighbour are dropped ([`crate::parts`]).
    part: Option<parts::GridPart>,
    /// Points dropped so.
    dropped: u64,
}

impl<'a> ImageSink<'a> {
    fn new(image: &'a mut ObjectImage, timing: &'a Timing, part: Option<parts::GridPart>) -> Self {
        ImageSink {
            image,
            error: None,
            timing,
            part,
            dropped: 0,
        }
    }
}

impl PointSink for ImageSink<'_> {
    fn receive(&mut self, batch: &SentBatch) {
        self.receive_all(std::slice::from_ref(batch));
    }

    /// One film send for all the batches a sampler step produced, so that film can split
    /// it across threads (the image is the same as sending them one by one).
    fn receive_all(&mut self, batches: &[SentBatch]) {
        let points: Vec<&SentPoints> = batches.iter().map(|b| &b.points).collect();
        let Some(part) = self.part else {
            self.send(&points, batches);
            return;
        };
        // Only point sets holding a neighbour's points are copied (without them).
        let kept: Vec<Option<SentPoints>> = batches
            .iter()
            .map(|b| parts::without_neighbours_points(b, &part))
            .collect();
        let points: Vec<&SentPoints> = points
            .into_iter()
            .zip(&kept)
            .map(|(p, k)| {
                let k = k.as_ref().unwrap_or(p);
                self.dropped += (p.len() - k.len()) as u64;
                k
            })
            .collect();
        self.send(&points, batches);
    }
}

impl ImageSink<'_> {
    /// One film send of the points, then of the batches' coverage.
    fn send(&mut self, points: &[&SentPoints], batches: &[SentBatch]) {
        // paps sends each leaf's boundary polygon with the vertex count film expects.
        const _: () = assert!(paps::POLY_VERTICES == film::COVERAGE_VERTICES);
        let points: Vec<PointBatch<'_>> = points
            .iter()
            .map(|p| PointBatch {
                x: &p.x,
                y: &p.y,
                z: &p.z,
                color: [&p.colour[0], &p.colour[1], &p.colour[2]],
                opacity: [&p.opacity[0], &p.opacity[1], &p.opacity[2]],
                front: &p.front,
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
    /// Samples `surface` into one object image, in `split × split` parts when `split > 1`
    /// (see [`crate::parts`]): the parts run in parallel, in groups, and are added into
    /// the primitive's image in grid order.
    #[allow(clippy::too_many_arguments)]
    fn sample_in_parts<S: PixelSpaceSurface>(
        &self,
        surface: &S,
        shader: &PrimShader<'_>,
        split: u32,
        frame: &FrameSetup,
        opts: &paps::Options,
        clamp: &(dyn Fn(&Bound3) -> [f32; 4] + Sync),
        new_image: &(dyn Fn([f32; 4]) -> Result<ObjectImage, String> + Sync),
    ) -> Result<(ObjectImage, paps::Stats), String> {
        let whole = UvRect {
            u0: 0.0,
            u1: 1.0,
            v0: 0.0,
            v1: 1.0,
        };
        if split <= 1 {
            let mut image = new_image(clamp(&surface.bound(whole)))?;
            let mut sink = ImageSink::new(&mut image, &frame.timing, None);
            let stats = self.sample(surface, shader, &mut sink, opts, &frame.timing)?;
            if let Some(e) = sink.error {
                return Err(e.to_string());
            }
            return Ok((image, stats));
        }
        let grid = parts::grid(split);
        // The primitive's image covers every part's box (each part's box is its own
        // conservative bound, not always inside the whole's).
        let boxes: Vec<[f32; 4]> = grid.iter().map(|p| clamp(&surface.bound(p.rect))).collect();
        let mut all = clamp(&surface.bound(whole));
        for b in &boxes {
            all = [
                all[0].min(b[0]),
                all[1].min(b[1]),
                all[2].max(b[2]),
                all[3].max(b[3]),
            ];
        }
        let image = new_image(all)?;
        let stats = paps::Stats {
            shading_rate: opts.shading_rate,
            ..paps::Stats::default()
        };
        // Every part is a task (first in, first out, so parts finish roughly in grid
        // order); whichever thread finishes the part that is next in grid order adds it,
        // and any finished parts behind it, into the primitive's image. No barrier, and
        // the additions happen in grid order whatever the schedule.
        let jobs: Vec<(parts::GridPart, [f32; 4])> = grid.into_iter().zip(boxes).collect();
        let merge = parts::InOrder::new((image, stats));
        rayon::scope_fifo(|scope| {
            for (k, (part, bounds)) in jobs.iter().enumerate() {
                let merge = &merge;
                scope.spawn_fifo(move |_| {
                    let run = || -> Result<(ObjectImage, paps::Stats, u64), String> {
                        let sub = parts::SubSurface {
                            inner: surface,
                            rect: part.rect,
                        };
                        let sub_shader = parts::SubShader {
                            inner: shader,
                            rect: part.rect,
                        };
                        let mut img = new_image(*bounds)?;
                        let mut sink = ImageSink::new(&mut img, &frame.timing, Some(*part));
                        let st = self.sample(&sub, &sub_shader, &mut sink, opts, &frame.timing)?;
                        if let Some(e) = sink.error {
                            return Err(e.to_string());
                        }
                        let dropped = sink.dropped;
                        Ok((img, st, dropped))
                    };
                    let fold = |acc: &mut (ObjectImage, paps::Stats),
                                (img, st, dropped): (ObjectImage, paps::Stats, u64)| {
                        let (image, stats) = acc;
                        frame
                            .timing
                            .time(Part::Filtering, || image.absorb(&img))
                            .map_err(|e| e.to_string())?;
                        parts::add_stats(stats, &st, dropped);
                        Ok(())
                    };
                    merge.finish(k, run(), fold);
                });
            }
        });
        let (image, stats) = merge.into_inner()?;
        Ok((image, stats))
    }

    /// Runs this job's sampler over `surface` (its mapping timed).
    fn sample(
        &self,
        surface: &impl PixelSpaceSurface,
        shader: &impl PointShader,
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
        // An object image covers a box, clipped to the frame grown by the filter (a box
        // through the eye plane is unbounded: it becomes the whole frame).
        let (w, h) = (frame.size.0 as f32, frame.size.1 as f32);
        let clamp = |b: &Bound3| {
            let cx = |x: f32| x.clamp(-hx - 1.0, w + hx + 1.0);
            let cy = |y: f32| y.clamp(-hy - 1.0, h + hy + 1.0);
            [cx(b.min[0]), cy(b.min[1]), cx(b.max[0]), cy(b.max[1])]
        };
        let sides = if a.sides == 1 { Sides::One } else { Sides::Two };
        let spp = (frame.pixel_samples.0 * frame.pixel_samples.1) as f32;
        let new_image = |bounds: [f32; 4]| {
            ObjectImage::new(
                bounds,
                PixelRect::frame(frame.size.0, frame.size.1),
                frame.filter.clone(),
                sides,
                spp,
            )
            .map_err(|e| e.to_string())
        };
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
        let whole_box = clamp(&whole);
        // Only the default sampler is cut into parts: the four-way mode stays the thesis's
        // (its per-loop table), and the uniform grid is the fixed baseline.
        let split = match self.sampler {
            Sampler::Adaptive => parts::split_for(f64::from(
                (whole_box[2] - whole_box[0]) * (whole_box[3] - whole_box[1]),
            )),
            _ => 1,
        };
        let (image, stats) = match displaced {
            Some(bound) => {
                let displaced = DisplacedSurface {
                    shader: &shader,
                    bound,
                };
                self.sample_in_parts(&displaced, &shader, split, frame, &opts, &clamp, &new_image)
            }
            None => {
                self.sample_in_parts(&surface, &shader, split, frame, &opts, &clamp, &new_image)
            }
        }?;
        Ok(Done {
            layer: frame.timing.time(Part::Filtering, || image.finalize()),
            stats,
        })
    }
}
