//! Cost of filtered lookups per point, on batches of 4096 points over a 256 × 256 RGB map:
//! bilinear (no footprint), trilinear (an isotropic 4-texel footprint), anisotropic (8 × 1
//! texels, eight probes), and the same trilinear lookups from a tiled texture file through
//! the tile cache (warm). `cargo bench -p texture`; divide the time by 4096.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use texture::{
    Depth, Footprint, Image, LookupOptions, MipSpec, Texture, TextureSearch, TextureSystem,
    write_texture,
};

const N: usize = 4096;

fn map() -> Image {
    let data = (0..256 * 256 * 3)
        .map(|k| ((k * 2654435761usize) >> 7 & 255) as f32 / 255.0)
        .collect();
    Image::new(256, 256, 3, Depth::U8, data).unwrap()
}

fn bench(c: &mut Criterion) {
    let img = map();
    let tex = Texture::from_image(&img, &MipSpec::default());
    let dir = tempfile::tempdir().unwrap();
    write_texture(&img, &dir.path().join("m.tx"), &MipSpec::default()).unwrap();
    let sys = TextureSystem::new(TextureSearch::new(Some(dir.path()), None));
    let tiled = sys.get("m.tx").0.unwrap();
    let s: Vec<f32> = (0..N).map(|k| (k % 64) as f32 / 64.0 + 0.001).collect();
    let t: Vec<f32> = (0..N).map(|k| (k / 64) as f32 / 64.0 + 0.002).collect();
    let zero = vec![0.0; N];
    let four = vec![4.0 / 256.0; N];
    let one = vec![1.0 / 256.0; N];
    let eight = vec![8.0 / 256.0; N];
    let point = Footprint {
        s: &s,
        t: &t,
        dsdx: &zero,
        dtdx: &zero,
        dsdy: &zero,
        dtdy: &zero,
    };
    let iso = Footprint {
        s: &s,
        t: &t,
        dsdx: &four,
        dtdx: &zero,
        dsdy: &zero,
        dtdy: &four,
    };
    let aniso = Footprint {
        s: &s,
        t: &t,
        dsdx: &eight,
        dtdx: &zero,
        dsdy: &zero,
        dtdy: &one,
    };
    let o = LookupOptions::default();
    let mut out = [vec![0.0; N], vec![0.0; N], vec![0.0; N]];
    let mut g = c.benchmark_group("lookup");
    g.throughput(Throughput::Elements(N as u64));
    for (name, tex, fp) in [
        ("bilinear", &tex, &point),
        ("trilinear", &tex, &iso),
        ("anisotropic_8x1", &tex, &aniso),
        ("tiled_trilinear", &*tiled, &iso),
    ] {
        g.bench_function(name, |b| {
            b.iter(|| {
                let [r, gg, bb] = &mut out;
                tex.lookup_footprint(fp, &o, &mut [&mut r[..], &mut gg[..], &mut bb[..]]);
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
