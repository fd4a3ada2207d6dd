//! OpenEXR through the `exr` crate: the first layer at its largest resolution, any sample
//! type. Channels are chosen by name the way an EXR's reader expects: `R`, `G`, `B` (and
//! `A`) make an RGB(A) image, `Y` (and `A`) a grey one; a file with neither keeps its first
//! four channels in the file's (alphabetical) order.

use std::io::Cursor;
use std::path::Path;

use exr::prelude::{FlatSamples, ReadChannels, ReadLayers};

use crate::error::{Result, TextureError};
use crate::image::{Depth, Image};

pub(super) fn read(path: &Path, bytes: &[u8]) -> Result<Image> {
    // The headers first: a hostile file must not make the decoder allocate its claimed
    // size before we have looked at it.
    let meta = exr::meta::MetaData::read_from_buffered(Cursor::new(bytes), false)
        .map_err(|e| TextureError::decode(path, "OpenEXR", e))?;
    let too_big = meta.headers.iter().any(|h| {
        let size = h.layer_size;
        size.0 > crate::image::MAX_SIDE || size.1 > crate::image::MAX_SIDE
    });
    if too_big {
        return Err(TextureError::unsupported(
            path,
            "OpenEXR image larger than 65536 on a side",
        ));
    }
    let image = exr::prelude::read()
        .no_deep_data()
        .largest_resolution_level()
        .all_channels()
        .first_valid_layer()
        .all_attributes()
        .from_buffered(Cursor::new(bytes))
        .map_err(|e| TextureError::decode(path, "OpenEXR", e))?;
    let layer = image.layer_data;
    let (w, h) = (layer.size.0, layer.size.1);
    let list = &layer.channel_data.list;
    let find = |name: &str| list.iter().position(|c| c.name.to_string() == name);
    let chosen: Vec<usize> = match (find("R"), find("G"), find("B"), find("Y"), find("A")) {
        (Some(r), Some(g), Some(b), _, a) => [Some(r), Some(g), Some(b), a]
            .into_iter()
            .flatten()
            .collect(),
        (_, _, _, Some(y), a) => [Some(y), a].into_iter().flatten().collect(),
        _ => (0..list.len().min(4)).collect(),
    };
    if chosen.is_empty() {
        return Err(TextureError::unsupported(
            path,
            "OpenEXR layer without channels",
        ));
    }
    let planes: Vec<Vec<f32>> = chosen
        .iter()
        .map(|&c| match &list[c].sample_data {
            FlatSamples::F16(v) => v.iter().map(|x| x.to_f32()).collect(),
            FlatSamples::F32(v) => v.clone(),
            FlatSamples::U32(v) => v.iter().map(|&x| x as f32).collect(),
        })
        .collect();
    let n = w * h;
    if planes.iter().any(|p| p.len() != n) {
        return Err(TextureError::unsupported(
            path,
            "OpenEXR channel of the wrong size",
        ));
    }
    let data = (0..n)
        .flat_map(|k| planes.iter().map(move |p| p[k]))
        .collect();
    super::assemble(path, (w, h, chosen.len()), Depth::F32, data)
}
