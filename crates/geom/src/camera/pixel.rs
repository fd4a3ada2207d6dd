//! The thesis's 3D pixel space (Step 2) and its view volume (Step 3).
//!
//! x and y are raster pixel coordinates (`floor` gives the pixel), z is depth scaled to
//! `[0, 1]` from the near to the far clipping plane. The z used here is **linear in
//! camera z**: `(z − near) / (far − near)`, not the projective `1 − near / z` a single
//! 4×4 matrix would give. Why:
//!
//! * The thesis composites object images with a weighted *average* of z (p. 26–29).
//!   Averages of linear depth are depths; averages of projective depth are not.
//! * With RISpec's default clipping (1e-10 to 1e38) projective depth is `1 − 1e-10/z`,
//!   which rounds to exactly 1 in `f32` for every visible point; linear depth keeps the
//!   relative precision of `z` (it is a scale and a tiny shift).
//! * A "z" display wants camera-space depth, which linear depth gives back exactly
//!   with [`Camera::camera_depth`].
//!
//! The price is that the mapping is a 4×4 matrix for x, y (with the divide) plus a
//! separate affine z; both are computed in `f64` and rounded once.
//!
//! Depths outside `[near, far]` always round to `f32` values outside `[0, 1]`, so a
//! clipped point can never look unclipped after rounding. With RISpec's default far
//! plane (1e38) the depth of anything nearer than about 1 unit is an `f32` subnormal:
//! still ordered, with a resolution of about 1e-7 camera units, but a device that
//! flushes subnormals to zero would lose it; scenes should set `Clipping`.
//!
//! Points at or behind the eye plane (z <= 0, perspective) have no raster position;
//! their x, y come out as if z were a tiny positive number, clamped to ±1e30, and their
//! depth is negative, so they are outside the view volume and never NaN.

use glam::{DVec3, Vec3};

use crate::Aabb;
use crate::aabb::widen;

use super::{Camera, Projection};
use crate::cull::{Frustum, Plane};

/// Points in 3D pixel space, structure-of-arrays.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PixelPoints {
    /// Raster x.
    pub x: Vec<f32>,
    /// Raster y (downwards).
    pub y: Vec<f32>,
    /// Depth in `[0, 1]` between near and far (outside that range: clipped).
    pub z: Vec<f32>,
}

impl PixelPoints {
    /// The number of points.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }
}

/// The view volume in 3D pixel space: `x ∈ [x0, x1]`, `y ∈ [y0, y1]`, `z ∈ [0, 1]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewVolume {
    /// Raster x range.
    pub x: (f32, f32),
    /// Raster y range.
    pub y: (f32, f32),
}

impl ViewVolume {
    /// Whether a 3D-pixel-space point lies in the volume (boundary included).
    pub fn contains(&self, p: Vec3) -> bool {
        (self.x.0..=self.x.1).contains(&p.x)
            && (self.y.0..=self.y.1).contains(&p.y)
            && (0.0..=1.0).contains(&p.z)
    }
}

const LIMIT: f64 = 1e30;

impl Camera {
    /// Depth in 3D pixel space of camera-space depth `z`: `(z − near) / (far − near)`.
    pub fn pixel_depth(&self, z: f32) -> f32 {
        self.depth_f32(f64::from(z))
    }

    /// Camera-space depth of a 3D-pixel-space depth (the inverse of
    /// [`Camera::pixel_depth`]).
    pub fn camera_depth(&self, z_pixel: f32) -> f32 {
        let (n, f) = self.near_far();
        (n + f64::from(z_pixel) * (f - n)) as f32
    }

    /// `f64` depth rounded to `f32` such that clipped depths stay outside `[0, 1]`.
    fn depth_f32(&self, z: f64) -> f32 {
        let (n, f) = self.near_far();
        let d = ((z - n) / (f - n)) as f32;
        if z < n {
            d.min(-f32::from_bits(1))
        } else if z > f {
            d.max(1.0 + f32::EPSILON)
        } else {
            d.clamp(0.0, 1.0)
        }
    }

    fn to_pixel_d(&self, p: DVec3) -> DVec3 {
        let (ax, bx, ay, by) = self.raster_coeffs();
        let (n, f) = self.near_far();
        let (x, y) = match self.projection() {
            Projection::Orthographic => (p.x, p.y),
            Projection::Perspective { .. } => {
                let z = p.z.max(n * 1e-6);
                (p.x / z, p.y / z)
            }
        };
        DVec3::new(
            (ax * x + bx).clamp(-LIMIT, LIMIT),
            (ay * y + by).clamp(-LIMIT, LIMIT),
            (p.z - n) / (f - n),
        )
    }

    /// One camera-space point in 3D pixel space.
    pub fn to_pixel(&self, p: Vec3) -> Vec3 {
        let q = self.to_pixel_d(p.as_dvec3());
        Vec3::new(q.x as f32, q.y as f32, self.depth_f32(f64::from(p.z)))
    }

    /// A batch of camera-space points (`x[i], y[i], z[i]` for `i` below the shortest
    /// length) in 3D pixel space, replacing the contents of `out`.
    pub fn to_pixel_batch(&self, x: &[f32], y: &[f32], z: &[f32], out: &mut PixelPoints) {
        let n = x.len().min(y.len()).min(z.len());
        out.x.clear();
        out.y.clear();
        out.z.clear();
        out.x.reserve(n);
        out.y.reserve(n);
        out.z.reserve(n);
        for i in 0..n {
            let q = self.to_pixel_d(DVec3::new(x[i].into(), y[i].into(), z[i].into()));
            out.x.push(q.x as f32);
            out.y.push(q.y as f32);
            out.z.push(self.depth_f32(f64::from(z[i])));
        }
    }

    /// A conservative 3D-pixel-space box of a camera-space box: every point of `b` that
    /// lies at or beyond the near clipping plane maps (by [`Camera::to_pixel`]) into it,
    /// and the box's depth range holds the depth of every point of `b`.
    ///
    /// Points nearer than the near plane are clipped (the spec's `Clipping`): they can
    /// never be seen, and their depth is below 0, inside the returned depth range, but
    /// their x and y need not be inside it. That is what culling needs, and it keeps a
    /// primitive behind the camera, or a piece reaching through the eye plane, from
    /// looking unbounded: for a perspective camera a box entirely nearer than the near
    /// plane has a depth range below 0 (nothing visible), and a box crossing it is
    /// projected from its part beyond the plane, where `x/z` and `y/z` are extreme at the
    /// corners.
    pub fn pixel_bound(&self, b: &Aabb) -> Aabb {
        if b.is_empty() {
            return Aabb::EMPTY;
        }
        if !b.is_finite() {
            return Aabb::EVERYTHING;
        }
        let (n, _) = self.near_far();
        let z_lo = self.depth_f32(f64::from(b.min.z));
        let z_hi = self.depth_f32(f64::from(b.max.z));
        let perspective = matches!(self.projection(), Projection::Perspective { .. });
        if perspective && f64::from(b.max.z) < n {
            // Entirely clipped by the near plane: any x and y, depths all below 0.
            return Aabb::new(
                Vec3::new(f32::NEG_INFINITY, f32::NEG_INFINITY, z_lo),
                Vec3::new(f32::INFINITY, f32::INFINITY, z_hi),
            );
        }
        let mut visible = *b;
        if perspective {
            visible.min.z = visible.min.z.max(n as f32);
        }
        let mut lo = DVec3::splat(f64::INFINITY);
        let mut hi = DVec3::splat(f64::NEG_INFINITY);
        for c in visible.corners() {
            let mut c = c.as_dvec3();
            // The f32 corner may round a hair below the near plane: project from it.
            if perspective {
                c.z = c.z.max(n);
            }
            let q = self.to_pixel_d(c);
            lo = lo.min(q);
            hi = hi.max(q);
        }
        // Depths are computed apart so that clipped ones keep their f32 rounding rule.
        lo.z = f64::from(z_lo);
        hi.z = f64::from(z_hi);
        widen(lo, hi, 0.0)
    }

    /// The view volume: the crop window's pixels (within the frame) grown by `margin`
    /// pixels on each side, for the pixel filter's reach beyond the edge.
    pub fn view_volume(&self, margin_x: f32, margin_y: f32) -> ViewVolume {
        let w = self.pixel_window();
        let (fw, fh) = self.frame_d();
        let (mx, my) = (f64::from(margin_x.max(0.0)), f64::from(margin_y.max(0.0)));
        let x0 = f64::from(w.x0) - mx;
        let x1 = f64::from(w.x1).min(fw) + mx;
        let y0 = f64::from(w.y0) - my;
        let y1 = f64::from(w.y1).min(fh) + my;
        ViewVolume {
            x: (x0 as f32, x1 as f32),
            y: (y0 as f32, y1 as f32),
        }
    }

    /// The camera-space half-spaces whose intersection maps exactly onto
    /// [`Camera::view_volume`] with the same margins.
    pub fn frustum(&self, margin_x: f32, margin_y: f32) -> Frustum {
        let vv = self.view_volume(margin_x, margin_y);
        let (x0, x1) = (f64::from(vv.x.0), f64::from(vv.x.1));
        let (y0, y1) = (f64::from(vv.y.0), f64::from(vv.y.1));
        let (ax, bx, ay, by) = self.raster_coeffs();
        let (n, f) = self.near_far();
        // raster_x >= x0  ⇔  ax·X + bx − x0 >= 0, X = x (ortho) or x/z (perspective,
        // multiplied through by z > 0, which the near plane guarantees).
        let side = |a: f64, b: f64, axis: usize| -> Plane {
            let mut nv = DVec3::ZERO;
            nv[axis] = a;
            match self.projection() {
                Projection::Orthographic => Plane { n: nv, d: b },
                Projection::Perspective { .. } => {
                    nv.z = b;
                    Plane { n: nv, d: 0.0 }
                }
            }
        };
        Frustum::from_planes([
            side(ax, bx - x0, 0),
            side(-ax, x1 - bx, 0),
            side(ay, by - y0, 1),
            side(-ay, y1 - by, 1),
            Plane { n: DVec3::Z, d: -n },
            Plane { n: -DVec3::Z, d: f },
        ])
    }
}
