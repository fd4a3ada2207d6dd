//! `MakeTexture`, `MakeLatLongEnvironment`, `MakeCubeFaceEnvironment` (and `MakeBump`,
//! which RISpec leaves implementation-defined and which is a texture here): read pictures,
//! build their pyramids with the request's filter and wrap modes, write a texture file.
//!
//! The levels are stored at the input's precision (8 or 16 bits, else float) so a
//! converted map is not larger than it must be; float inputs stay float.

use std::path::Path;

use crate::error::{Result, TextureError};
use crate::file::{TILE, write_texture_file};
use crate::filter::Filter;
use crate::image::Image;
use crate::meta::{Kind, Meta};
use crate::mip::{MipSpec, build_pyramid};
use crate::read::read_image;
use crate::wrap::Wrap;

/// `MakeTexture picturename texturename swrap twrap filter swidth twidth`.
pub fn make_texture(
    input: &Path,
    output: &Path,
    swrap: Wrap,
    twrap: Wrap,
    filter: Filter,
    swidth: f32,
    twidth: f32,
) -> Result<()> {
    let image = read_image(input)?;
    let spec = checked_spec(swrap, twrap, filter, swidth, twidth)?;
    write_texture(&image, output, &spec)
}

/// `MakeBump`: RISpec leaves bump maps' format to the implementation; here one is a
/// texture whose first channel is the height, looked up like any other.
pub fn make_bump(
    input: &Path,
    output: &Path,
    swrap: Wrap,
    twrap: Wrap,
    filter: Filter,
    swidth: f32,
    twidth: f32,
) -> Result<()> {
    make_texture(input, output, swrap, twrap, filter, swidth, twidth)
}

/// [`make_texture`] of an image already in memory.
pub fn write_texture(image: &Image, output: &Path, spec: &MipSpec) -> Result<()> {
    write(&[image], output, Kind::Texture, spec)
}

/// `MakeLatLongEnvironment picturename texturename filter swidth twidth`: periodic in s
/// (longitude), clamped in t (latitude).
pub fn make_latlong_environment(
    input: &Path,
    output: &Path,
    filter: Filter,
    swidth: f32,
    twidth: f32,
) -> Result<()> {
    let image = read_image(input)?;
    let spec = checked_spec(Wrap::Periodic, Wrap::Clamp, filter, swidth, twidth)?;
    write(&[&image], output, Kind::LatLong, &spec)
}

/// `MakeCubeFaceEnvironment px nx py ny pz nz texturename fov filter swidth twidth`: six
/// images of one size, each seen with a `fov`-degree field of view (see [`crate::env`]),
/// clamped at their edges.
pub fn make_cube_face_environment(
    inputs: [&Path; 6],
    output: &Path,
    fov: f32,
    filter: Filter,
    swidth: f32,
    twidth: f32,
) -> Result<()> {
    if !(fov.is_finite() && fov > 0.0 && fov < 180.0) {
        return Err(TextureError::invalid(format!(
            "MakeCubeFaceEnvironment: field of view {fov}° (want 0 to 180)"
        )));
    }
    let images = inputs
        .iter()
        .map(|p| read_image(p))
        .collect::<Result<Vec<_>>>()?;
    let spec = checked_spec(Wrap::Clamp, Wrap::Clamp, filter, swidth, twidth)?;
    let refs: Vec<&Image> = images.iter().collect();
    write(&refs, output, Kind::CubeFace { fov }, &spec)
}

/// The wrap mode a request names, or an error that lists the valid ones.
pub fn parse_wrap(name: &str) -> Result<Wrap> {
    Wrap::parse(name).ok_or_else(|| {
        TextureError::invalid(format!(
            "unknown wrap mode \"{name}\" (want \"periodic\", \"clamp\" or \"black\")"
        ))
    })
}

/// The filter a request names, or an error that lists the valid ones.
pub fn parse_filter(name: &str) -> Result<Filter> {
    Filter::parse(name).ok_or_else(|| {
        TextureError::invalid(format!(
            "unknown filter \"{name}\" (want \"box\", \"triangle\", \"catmull-rom\", \"b-spline\", \"gaussian\" or \"sinc\")"
        ))
    })
}

fn checked_spec(
    swrap: Wrap,
    twrap: Wrap,
    filter: Filter,
    swidth: f32,
    twidth: f32,
) -> Result<MipSpec> {
    for (name, w) in [("swidth", swidth), ("twidth", twidth)] {
        if !(w.is_finite() && w > 0.0 && w <= 64.0) {
            return Err(TextureError::invalid(format!(
                "filter {name} {w} (want 0 to 64)"
            )));
        }
    }
    Ok(MipSpec {
        swrap,
        twrap,
        filter,
        swidth,
        twidth,
    })
}

fn write(images: &[&Image], output: &Path, kind: Kind, spec: &MipSpec) -> Result<()> {
    let first = images
        .first()
        .ok_or_else(|| TextureError::invalid("no image to make a texture of"))?;
    let same = images.iter().all(|i| {
        (i.width(), i.height(), i.channels()) == (first.width(), first.height(), first.channels())
    });
    if !same {
        return Err(TextureError::invalid(
            "environment faces of different sizes or channel counts",
        ));
    }
    // The lowest precision that holds every input.
    let depth = images.iter().map(|i| i.depth()).max_by_key(|d| match d {
        crate::Depth::U8 => 0,
        crate::Depth::U16 => 1,
        crate::Depth::F32 => 2,
    });
    let planes: Vec<Vec<Image>> = images.iter().map(|i| build_pyramid(i, spec)).collect();
    let meta = Meta {
        kind,
        swrap: spec.swrap,
        twrap: spec.twrap,
        filter: spec.filter,
        swidth: spec.swidth,
        twidth: spec.twidth,
        planes: planes.len(),
        levels: planes[0].len(),
    };
    write_texture_file(
        output,
        &planes,
        &meta,
        depth.unwrap_or(crate::Depth::F32),
        TILE,
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn request_names_parse_or_say_what_is_valid() {
        assert_eq!(parse_wrap("clamp").unwrap(), Wrap::Clamp);
        assert_eq!(parse_filter("catmull-rom").unwrap(), Filter::CatmullRom);
        let e = parse_wrap("mirror").unwrap_err().to_string();
        assert!(e.contains("mirror") && e.contains("periodic"), "{e}");
        let e = parse_filter("lanczos").unwrap_err().to_string();
        assert!(e.contains("lanczos") && e.contains("gaussian"), "{e}");
    }
}
