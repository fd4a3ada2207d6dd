//! Paint vs zbuffer (and hidden) on two overlapping opaque disks: the near red one first, then the far
//! green one. "paint" puts the later (green) over; "zbuffer" keeps the nearer (red).
//! Coverage is exact (box 1×1) but for hairline T-junction cracks between leaves of
//! different sizes along the disks' curved u-lines (under 1% of a pixel here).

mod common;

use common::render_image;

fn scene(hider: &str) -> String {
    format!(
        r#"Display "{{dir}}/h.exr" "exr" "rgba"
Format 32 32 1
ScreenWindow -2 2 -2 2
Hider "{hider}"
PixelFilter "box" 1 1
WorldBegin
  AttributeBegin
    Color [1 0 0]
    Translate -0.5 0 4
    Disk 0 1 360
  AttributeEnd
  AttributeBegin
    Color [0 1 0]
    Translate 0.5 0 6
    Disk 0 1 360
  AttributeEnd
WorldEnd
"#
    )
}

#[test]
fn paint_follows_stream_order_zbuffer_follows_depth() {
    // The overlap's centre is raster (16, 16): 8 px per unit.
    let p = 16 * 32 + 16;
    let paint = render_image(&scene("paint")).rgba(p);
    assert!(paint[1] > 0.98 && paint[0] < 0.02, "paint: {paint:?}");
    let z = render_image(&scene("zbuffer")).rgba(p);
    assert!(z[0] > 0.98 && z[1] < 0.02, "zbuffer: {z:?}");
    // Away from the overlap each disk shows itself in both.
    for img in [
        render_image(&scene("paint")),
        render_image(&scene("zbuffer")),
    ] {
        assert!(img.rgba(16 * 32 + 9)[0] > 0.98);
        assert!(img.rgba(16 * 32 + 23)[1] > 0.98);
    }
}

#[test]
fn hidden_and_its_alias_follow_depth() {
    // "hidden", the default, resolves by depth per sample; "stochastic" (PRMan's later
    // name for it) is the same hider, so the same image.
    let p = 16 * 32 + 16;
    let hidden = render_image(&scene("hidden"));
    let h = hidden.rgba(p);
    assert!(h[0] > 0.98 && h[1] < 0.02, "hidden: {h:?}");
    let alias = render_image(&scene("stochastic"));
    assert_eq!(
        (0..hidden.len())
            .map(|k| hidden.rgba(k))
            .collect::<Vec<_>>(),
        (0..alias.len()).map(|k| alias.rgba(k)).collect::<Vec<_>>()
    );
}
