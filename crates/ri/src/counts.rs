//! How many values each storage class holds for a primitive (RISpec 3.2 §5, the table at
//! the start of each primitive's section), and the check of a parameter list against them.
//!
//! The counts also validate the primitive's own arguments (a PointsPolygons whose
//! `nvertices` do not sum to the length of `vertices`, a PatchMesh whose `nu` does not fit
//! its basis step, a NuPatch with the wrong number of knots), because the same arithmetic
//! is needed for both.

use crate::decl::Class;
use crate::params::ParamList;
use crate::primitive::{CurveKind, Geometry, PatchKind, Wrap};

/// The number of elements of each class; `constant` is always 1 and `facevertex` counts
/// as `facevarying`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    pub uniform: usize,
    pub varying: usize,
    pub vertex: usize,
    pub facevarying: usize,
}

impl Counts {
    pub const fn new(uniform: usize, varying: usize, vertex: usize, facevarying: usize) -> Self {
        Counts {
            uniform,
            varying,
            vertex,
            facevarying,
        }
    }

    /// One of everything: what a shader's or an option's parameters are counted against.
    pub const ONE: Counts = Counts::new(1, 1, 1, 1);

    pub fn of(&self, class: Class) -> usize {
        match class {
            Class::Constant => 1,
            Class::Uniform => self.uniform,
            Class::Varying => self.varying,
            Class::Vertex => self.vertex,
            Class::FaceVarying | Class::FaceVertex => self.facevarying,
        }
    }
}

/// The basis steps in force, needed by PatchMesh and Curves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Steps {
    pub ustep: usize,
    pub vstep: usize,
}

/// The largest element count a primitive may claim; bounds memory and arithmetic.
const LIMIT: usize = 1 << 31;

fn sum(v: &[usize]) -> Result<usize, String> {
    v.iter()
        .try_fold(0usize, |a, &b| a.checked_add(b).filter(|&s| s < LIMIT))
        .ok_or_else(|| "counts overflow".to_owned())
}

/// A mesh of faces with `nvertices[f]` corners each, indexing `vertices`: one uniform
/// value per face, one varying and vertex value per point, one facevarying per corner.
fn mesh_counts(nvertices: &[usize], vertices: &[usize]) -> Result<Counts, String> {
    let fv = sum(nvertices)?;
    if fv != vertices.len() {
        return Err(format!(
            "nvertices sum to {fv} but vertices has {} indices",
            vertices.len()
        ));
    }
    let v = max_index_plus_one(vertices);
    Ok(Counts::new(nvertices.len(), v, v, fv))
}

fn max_index_plus_one(v: &[usize]) -> usize {
    v.iter().max().map_or(0, |m| m + 1)
}

fn mul(a: usize, b: usize) -> Result<usize, String> {
    a.checked_mul(b)
        .filter(|&p| p < LIMIT)
        .ok_or_else(|| "counts overflow".to_owned())
}

/// Patches along one direction of a bicubic PatchMesh, and the varying count there.
fn bicubic_dir(n: usize, wrap: Wrap, step: usize, dir: &str) -> Result<(usize, usize), String> {
    if step == 0 {
        return Err(format!("basis {dir}step is 0"));
    }
    match wrap {
        Wrap::Periodic => {
            if n == 0 || !n.is_multiple_of(step) {
                return Err(format!(
                    "n{dir} = {n} is not a positive multiple of the basis {dir}step {step} (periodic)"
                ));
            }
            Ok((n / step, n / step))
        }
        Wrap::NonPeriodic => {
            if n < 4 || !(n - 4).is_multiple_of(step) {
                return Err(format!(
                    "n{dir} = {n} must be 4 + k·{step} (the basis {dir}step) for a nonperiodic mesh"
                ));
            }
            let p = (n - 4) / step + 1;
            Ok((p, p + 1))
        }
    }
}

fn bilinear_dir(n: usize, wrap: Wrap, dir: &str) -> Result<usize, String> {
    match wrap {
        Wrap::Periodic if n >= 1 => Ok(n),
        Wrap::NonPeriodic if n >= 2 => Ok(n - 1),
        _ => Err(format!("n{dir} = {n} is too small for a bilinear mesh")),
    }
}

/// How many faces (or loops) of a mesh have fewer than 3 vertices. Such faces are legal
/// RIB that exporters do write; they enclose no area, so the renderer skips them while the
/// rest of the mesh (and the counting of its per-face values) stands.
pub fn degenerate_faces(geom: &Geometry) -> usize {
    match geom {
        Geometry::PointsPolygons { nvertices, .. }
        | Geometry::PointsGeneralPolygons { nvertices, .. }
        | Geometry::SubdivisionMesh { nvertices, .. } => {
            nvertices.iter().filter(|&&n| n < 3).count()
        }
        _ => 0,
    }
}

/// The counts of a primitive, validating its arguments.
pub fn counts(geom: &Geometry, steps: Steps) -> Result<Counts, String> {
    Ok(match geom {
        Geometry::Sphere { .. }
        | Geometry::Cone { .. }
        | Geometry::Cylinder { .. }
        | Geometry::Hyperboloid { .. }
        | Geometry::Paraboloid { .. }
        | Geometry::Disk { .. }
        | Geometry::Torus { .. } => Counts::new(1, 4, 4, 4),
        Geometry::Polygon { nvertices: n } => {
            if *n < 3 {
                return Err(format!("a polygon needs at least 3 vertices, not {n}"));
            }
            Counts::new(1, *n, *n, *n)
        }
        Geometry::GeneralPolygon { nvertices } => {
            if nvertices.is_empty() || nvertices.iter().any(|&n| n < 3) {
                return Err("every loop needs at least 3 vertices".into());
            }
            let n = sum(nvertices)?;
            Counts::new(1, n, n, n)
        }
        Geometry::PointsPolygons {
            nvertices,
            vertices,
        } => mesh_counts(nvertices, vertices)?,
        Geometry::PointsGeneralPolygons {
            nloops,
            nvertices,
            vertices,
        } => {
            if nloops.contains(&0) {
                return Err("every polygon needs at least one loop".into());
            }
            let nl = sum(nloops)?;
            if nl != nvertices.len() {
                return Err(format!(
                    "nloops sum to {nl} but nvertices has {} entries",
                    nvertices.len()
                ));
            }
            let fv = sum(nvertices)?;
            if fv != vertices.len() {
                return Err(format!(
                    "nvertices sum to {fv} but vertices has {} indices",
                    vertices.len()
                ));
            }
            let v = max_index_plus_one(vertices);
            Counts::new(nloops.len(), v, v, fv)
        }
        Geometry::Patch { kind } => match kind {
            PatchKind::Bilinear => Counts::new(1, 4, 4, 4),
            PatchKind::Bicubic => Counts::new(1, 4, 16, 4),
        },
        Geometry::PatchMesh {
            kind,
            nu,
            uwrap,
            nv,
            vwrap,
        } => {
            let vertex = mul(*nu, *nv)?;
            match kind {
                PatchKind::Bilinear => {
                    let pu = bilinear_dir(*nu, *uwrap, "u")?;
                    let pv = bilinear_dir(*nv, *vwrap, "v")?;
                    Counts::new(mul(pu, pv)?, vertex, vertex, vertex)
                }
                PatchKind::Bicubic => {
                    let (pu, vu) = bicubic_dir(*nu, *uwrap, steps.ustep, "u")?;
                    let (pv, vv) = bicubic_dir(*nv, *vwrap, steps.vstep, "v")?;
                    let varying = mul(vu, vv)?;
                    Counts::new(mul(pu, pv)?, varying, vertex, varying)
                }
            }
        }
        Geometry::NuPatch {
            nu,
            uorder,
            uknot,
            nv,
            vorder,
            vknot,
            ..
        } => {
            for (n, order, knots, dir) in [(nu, uorder, uknot, "u"), (nv, vorder, vknot, "v")] {
                if *order < 1 || n < order {
                    return Err(format!(
                        "n{dir} = {n} must be at least {dir}order = {order} ≥ 1"
                    ));
                }
                if knots.len() != n + order {
                    return Err(format!(
                        "{dir}knot has {} values; n{dir} + {dir}order = {}",
                        knots.len(),
                        n + order
                    ));
                }
                if knots.windows(2).any(|w| w[1] < w[0]) {
                    return Err(format!("{dir}knot is not non-decreasing"));
                }
            }
            let uniform = mul(1 + nu - uorder, 1 + nv - vorder)?;
            let varying = mul(2 + nu - uorder, 2 + nv - vorder)?;
            Counts::new(uniform, varying, mul(*nu, *nv)?, varying)
        }
        Geometry::SubdivisionMesh {
            nvertices,
            vertices,
            ..
        } => mesh_counts(nvertices, vertices)?,
        Geometry::Points { npoints } => Counts::new(1, *npoints, *npoints, *npoints),
        Geometry::Curves {
            kind,
            nvertices,
            wrap,
        } => {
            let vertex = sum(nvertices)?;
            let mut varying = 0usize;
            for &n in nvertices {
                let segs = match (kind, wrap) {
                    (CurveKind::Linear, Wrap::NonPeriodic) if n >= 2 => n,
                    (CurveKind::Linear, Wrap::Periodic) if n >= 2 => n,
                    (CurveKind::Cubic, Wrap::NonPeriodic)
                        if steps.vstep > 0 && n >= 4 && (n - 4) % steps.vstep == 0 =>
                    {
                        (n - 4) / steps.vstep + 2
                    }
                    (CurveKind::Cubic, Wrap::Periodic)
                        if steps.vstep > 0 && n > 0 && n % steps.vstep == 0 =>
                    {
                        n / steps.vstep
                    }
                    _ => {
                        return Err(format!(
                            "a curve of {n} vertices does not fit the {} {} basis (vstep {})",
                            if *wrap == Wrap::Periodic {
                                "periodic"
                            } else {
                                "nonperiodic"
                            },
                            if *kind == CurveKind::Cubic {
                                "cubic"
                            } else {
                                "linear"
                            },
                            steps.vstep
                        ));
                    }
                };
                varying += segs;
            }
            Counts::new(nvertices.len(), varying, vertex, varying)
        }
        Geometry::Blobby { nleaf, .. } => Counts::new(1, *nleaf, *nleaf, *nleaf),
        Geometry::Procedural { .. } | Geometry::Named { .. } => Counts::new(1, 1, 1, 1),
    })
}

/// The vertex count implied by the position parameter (`P`, `Pw` or `Pz`) of a list, for
/// Polygon and Points whose size comes from their data.
pub fn vertices_from_positions(params: &ParamList) -> Result<usize, String> {
    for (name, size) in [("P", 3usize), ("Pw", 4), ("Pz", 1)] {
        if let Some(p) = params.get(name) {
            let n = p.data.len();
            let size = size * p.decl.array.unwrap_or(1);
            if n % size != 0 {
                return Err(format!(
                    "\"{name}\" has {n} values, not a multiple of {size}"
                ));
            }
            return Ok(n / size);
        }
    }
    Err("the primitive has no \"P\" (or \"Pw\") parameter".into())
}

/// Checks every parameter's length against its class. The error names the parameter.
pub fn check(params: &ParamList, counts: &Counts, ncolor: usize) -> Result<(), (usize, String)> {
    for (i, p) in params.params.iter().enumerate() {
        let n = counts.of(p.decl.class);
        let size = p.decl.element_size(ncolor);
        let want = n.saturating_mul(size);
        if p.data.len() != want {
            return Err((
                i,
                format!(
                    "parameter \"{}\" ({}) has {} values; expected {want} ({n} {} × {size})",
                    p.name,
                    p.decl,
                    p.data.len(),
                    p.decl.class.name()
                ),
            ));
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    const S3: Steps = Steps { ustep: 3, vstep: 3 };

    fn c(g: Geometry) -> Counts {
        counts(&g, S3).unwrap()
    }

    #[test]
    fn quadrics_and_polygons() {
        let s = Geometry::Sphere {
            radius: 1.0,
            zmin: -1.0,
            zmax: 1.0,
            thetamax: 360.0,
        };
        assert_eq!(c(s), Counts::new(1, 4, 4, 4));
        assert_eq!(
            c(Geometry::Polygon { nvertices: 5 }),
            Counts::new(1, 5, 5, 5)
        );
        assert_eq!(
            c(Geometry::GeneralPolygon {
                nvertices: vec![4, 3]
            }),
            Counts::new(1, 7, 7, 7)
        );
        // Two triangles sharing an edge: 4 distinct vertices, 6 face-vertices.
        assert_eq!(
            c(Geometry::PointsPolygons {
                nvertices: vec![3, 3],
                vertices: vec![0, 1, 2, 2, 1, 3]
            }),
            Counts::new(2, 4, 4, 6)
        );
        assert_eq!(
            c(Geometry::PointsGeneralPolygons {
                nloops: vec![2, 1],
                nvertices: vec![4, 3, 3],
                vertices: vec![0, 1, 2, 3, 4, 5, 6, 0, 1, 7]
            }),
            Counts::new(2, 8, 8, 10)
        );
        assert!(
            counts(
                &Geometry::PointsPolygons {
                    nvertices: vec![3],
                    vertices: vec![0, 1]
                },
                S3
            )
            .is_err()
        );
    }

    fn bicubic_mesh(nu: usize, uwrap: Wrap, nv: usize, vwrap: Wrap) -> Geometry {
        Geometry::PatchMesh {
            kind: PatchKind::Bicubic,
            nu,
            uwrap,
            nv,
            vwrap,
        }
    }

    #[test]
    fn patches() {
        let bic = Geometry::Patch {
            kind: PatchKind::Bicubic,
        };
        assert_eq!(c(bic), Counts::new(1, 4, 16, 4));
        // Nonperiodic bicubic 7×4 with step 3: 2×1 patches, varying (2+1)×(1+1).
        let pm = bicubic_mesh(7, Wrap::NonPeriodic, 4, Wrap::NonPeriodic);
        assert_eq!(c(pm), Counts::new(2, 6, 28, 6));
        // Periodic in u with step 3, 6 points: 2 patches, 2 varying.
        let pm = bicubic_mesh(6, Wrap::Periodic, 4, Wrap::NonPeriodic);
        assert_eq!(c(pm), Counts::new(2, 4, 24, 4));
        // Step 1 (B-spline): 6 nonperiodic points give 3 patches.
        let pm = bicubic_mesh(6, Wrap::NonPeriodic, 4, Wrap::NonPeriodic);
        let s1 = Steps { ustep: 1, vstep: 1 };
        assert_eq!(counts(&pm, s1).unwrap(), Counts::new(3, 8, 24, 8));
        assert!(
            counts(&pm, S3).is_err(),
            "6 does not fit step 3 nonperiodic"
        );
        let bl = Geometry::PatchMesh {
            kind: PatchKind::Bilinear,
            nu: 3,
            uwrap: Wrap::Periodic,
            nv: 2,
            vwrap: Wrap::NonPeriodic,
        };
        assert_eq!(c(bl), Counts::new(3, 6, 6, 6));
    }

    #[test]
    fn nurbs_subdiv_points_curves_blobby() {
        let nu = Geometry::NuPatch {
            nu: 4,
            uorder: 4,
            uknot: vec![0., 0., 0., 0., 1., 1., 1., 1.],
            umin: 0.0,
            umax: 1.0,
            nv: 5,
            vorder: 3,
            vknot: vec![0., 0., 0., 1., 2., 3., 3., 3.],
            vmin: 0.0,
            vmax: 3.0,
        };
        assert_eq!(c(nu.clone()), Counts::new(3, 8, 20, 8));
        let mut bad = nu;
        if let Geometry::NuPatch { uknot, .. } = &mut bad {
            uknot.pop();
        }
        assert!(counts(&bad, S3).is_err());
        let sd = Geometry::SubdivisionMesh {
            scheme: "catmull-clark".into(),
            nvertices: vec![4, 4],
            vertices: vec![0, 1, 4, 3, 1, 2, 5, 4],
            tags: vec![],
        };
        assert_eq!(c(sd), Counts::new(2, 6, 6, 8));
        assert_eq!(c(Geometry::Points { npoints: 9 }), Counts::new(1, 9, 9, 9));
        let cubic = Geometry::Curves {
            kind: CurveKind::Cubic,
            nvertices: vec![4, 7],
            wrap: Wrap::NonPeriodic,
        };
        assert_eq!(c(cubic), Counts::new(2, 2 + 3, 11, 5));
        let lin = Geometry::Curves {
            kind: CurveKind::Linear,
            nvertices: vec![3],
            wrap: Wrap::Periodic,
        };
        assert_eq!(c(lin), Counts::new(1, 3, 3, 3));
        let per = Geometry::Curves {
            kind: CurveKind::Cubic,
            nvertices: vec![6],
            wrap: Wrap::Periodic,
        };
        assert_eq!(c(per), Counts::new(1, 2, 6, 2));
        let bl = Geometry::Blobby {
            nleaf: 2,
            code: vec![],
            floats: vec![],
            strings: vec![],
        };
        assert_eq!(c(bl), Counts::new(1, 2, 2, 2));
    }
}
