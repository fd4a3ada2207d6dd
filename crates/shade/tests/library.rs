//! Building shaders from the graphics state: defaults, fallbacks and warn-once.

mod common;

use common::{Warnings, floats, light, shader};
use glam::DMat4;
use rib::Value;
use std::sync::Arc;

use shade::{DISPLACEMENTS, IMAGERS, LIGHTS, SURFACES, ShaderLibrary, VOLUMES};

#[test]
fn an_unknown_surface_warns_once_and_falls_back_to_the_default() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let wood = shader("wood", &[("Kd", Value::Float(0.3))], DMat4::IDENTITY);
    for _ in 0..3 {
        let s = lib.surface(Some(&wood), &mut w.sink());
        assert_eq!(s.name(), "defaultsurface");
    }
    assert_eq!(w.0.len(), 1, "{:?}", w.0);
    assert!(w.0[0].contains("\"wood\"") && w.0[0].contains("default surface"));
}

#[test]
fn an_unknown_parameter_warns_once_with_its_location() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    // matte has no Ks; it is the second parameter, located at column 11.
    let m = shader(
        "matte",
        &[("Kd", Value::Float(0.5)), ("Ks", Value::Float(0.3))],
        DMat4::IDENTITY,
    );
    lib.surface(Some(&m), &mut w.sink());
    lib.surface(Some(&m), &mut w.sink());
    assert_eq!(w.0.len(), 1, "{:?}", w.0);
    assert!(w.0[0].starts_with("t.rib:1:11:"), "{}", w.0[0]);
    assert!(w.0[0].contains("\"Ks\"") && w.0[0].contains("\"matte\""));
    // The same parameter on another shader is another warning.
    let c = shader("constant", &[("Ks", Value::Float(0.3))], DMat4::IDENTITY);
    lib.surface(Some(&c), &mut w.sink());
    assert_eq!(w.0.len(), 2);
}

#[test]
fn a_mistyped_parameter_warns_and_keeps_the_default() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let m = shader(
        "plastic",
        &[
            ("string Kd", Value::String("x".into())),
            ("roughness", Value::Float(0.0)),
        ],
        DMat4::IDENTITY,
    );
    let s = lib.surface(Some(&m), &mut w.sink());
    assert_eq!(s.name(), "plastic");
    assert_eq!(w.0.len(), 2, "{:?}", w.0);
    assert!(
        w.0.iter()
            .any(|m| m.contains("\"Kd\"") && m.contains("default"))
    );
    assert!(w.0.iter().any(|m| m.contains("roughness")));
}

#[test]
fn every_builtin_builds_with_its_own_parameters_silently() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let surfaces = [
        ("constant", vec![]),
        (
            "matte",
            vec![("Ka", Value::Float(1.0)), ("Kd", Value::Float(1.0))],
        ),
        (
            "plastic",
            vec![
                ("Ka", Value::Float(1.0)),
                ("Kd", Value::Float(0.5)),
                ("Ks", Value::Float(0.5)),
                ("roughness", Value::Float(0.1)),
                ("specularcolor", floats(&[1.0, 1.0, 1.0])),
            ],
        ),
        (
            "defaultsurface",
            vec![("Ka", Value::Float(0.2)), ("Kd", Value::Float(0.8))],
        ),
        (
            "metal",
            vec![
                ("Ka", Value::Float(1.0)),
                ("Ks", Value::Float(1.0)),
                ("roughness", Value::Float(0.1)),
            ],
        ),
        (
            "shinymetal",
            vec![
                ("Ka", Value::Float(1.0)),
                ("Ks", Value::Float(1.0)),
                ("Kr", Value::Float(1.0)),
                ("roughness", Value::Float(0.1)),
                ("texturename", Value::String(String::new())),
            ],
        ),
        (
            "paintedplastic",
            vec![
                ("Ka", Value::Float(1.0)),
                ("Kd", Value::Float(0.5)),
                ("Ks", Value::Float(0.5)),
                ("roughness", Value::Float(0.1)),
                ("specularcolor", floats(&[1.0, 1.0, 1.0])),
                ("texturename", Value::String(String::new())),
            ],
        ),
    ];
    for (name, params) in &surfaces {
        let s = lib.surface(Some(&shader(name, params, DMat4::IDENTITY)), &mut w.sink());
        assert_eq!(s.name(), *name);
    }
    let lights = [
        light(
            "ambientlight",
            &[
                ("intensity", Value::Float(1.0)),
                ("lightcolor", floats(&[1.0; 3])),
            ],
            DMat4::IDENTITY,
        ),
        light(
            "distantlight",
            &[
                ("intensity", Value::Float(1.0)),
                ("lightcolor", floats(&[1.0; 3])),
                ("from", floats(&[0.0, 0.0, 0.0])),
                ("to", floats(&[0.0, 0.0, 1.0])),
            ],
            DMat4::IDENTITY,
        ),
        light(
            "pointlight",
            &[("from", floats(&[0.0, 1.0, 0.0]))],
            DMat4::IDENTITY,
        ),
        light(
            "spotlight",
            &[
                ("intensity", Value::Float(1.0)),
                ("lightcolor", floats(&[1.0; 3])),
                ("from", floats(&[0.0, 0.0, 0.0])),
                ("to", floats(&[0.0, 0.0, 1.0])),
                ("coneangle", Value::Float(0.5)),
                ("conedeltaangle", Value::Float(0.1)),
                ("beamdistribution", Value::Float(2.0)),
            ],
            DMat4::IDENTITY,
        ),
    ];
    assert_eq!(lib.lights(&lights, &mut w.sink()).len(), 4);
    let bumpy = shader(
        "bumpy",
        &[
            ("amplitude", Value::Float(0.1)),
            ("texturename", Value::String(String::new())),
        ],
        DMat4::IDENTITY,
    );
    let d = lib.displacement(Some(&bumpy), &mut w.sink()).unwrap();
    assert_eq!(d.name(), "bumpy");
    let fog = shader(
        "fog",
        &[
            ("distance", Value::Float(2.0)),
            ("background", floats(&[0.5; 3])),
        ],
        DMat4::IDENTITY,
    );
    let depthcue = shader(
        "depthcue",
        &[
            ("mindistance", Value::Float(0.1)),
            ("maxdistance", Value::Float(0.9)),
            ("background", floats(&[0.5; 3])),
        ],
        DMat4::IDENTITY,
    );
    for v in [&fog, &depthcue] {
        let built = lib.volume(Some(v), &mut w.sink()).unwrap();
        assert_eq!(built.name(), v.name);
    }
    let bg = shader(
        "background",
        &[("background", floats(&[0.5; 3]))],
        DMat4::IDENTITY,
    );
    assert_eq!(
        lib.imager(Some(&bg), &mut w.sink()).unwrap().name(),
        "background"
    );
    assert!(w.0.is_empty(), "{:?}", w.0);
}

#[test]
fn the_name_lists_are_what_builds() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    for name in SURFACES {
        let s = lib.surface(Some(&shader(name, &[], DMat4::IDENTITY)), &mut w.sink());
        assert_eq!(s.name(), *name);
    }
    for name in LIGHTS {
        assert_eq!(
            lib.lights(&[light(name, &[], DMat4::IDENTITY)], &mut w.sink())
                .len(),
            1
        );
    }
    for name in DISPLACEMENTS {
        assert!(
            lib.displacement(Some(&shader(name, &[], DMat4::IDENTITY)), &mut w.sink())
                .is_some()
        );
    }
    for name in VOLUMES {
        assert!(
            lib.volume(Some(&shader(name, &[], DMat4::IDENTITY)), &mut w.sink())
                .is_some()
        );
    }
    for name in IMAGERS {
        assert!(
            lib.imager(Some(&shader(name, &[], DMat4::IDENTITY)), &mut w.sink())
                .is_some()
        );
    }
    // texture_mapper without a mapname is the one that warns.
    assert_eq!(w.0.len(), 1, "{:?}", w.0);
    assert!(w.0[0].contains("mapname"));
}

#[test]
fn absent_or_unknown_optional_shaders_are_none_and_unknown_ones_warn_once() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    assert!(lib.displacement(None, &mut w.sink()).is_none());
    assert!(lib.volume(None, &mut w.sink()).is_none());
    assert!(lib.imager(None, &mut w.sink()).is_none());
    assert!(w.0.is_empty());
    let dented = shader("dented", &[], DMat4::IDENTITY);
    let smoke = shader("smoke", &[], DMat4::IDENTITY);
    let sepia = shader("sepia", &[], DMat4::IDENTITY);
    for _ in 0..3 {
        assert!(lib.displacement(Some(&dented), &mut w.sink()).is_none());
        assert!(lib.volume(Some(&smoke), &mut w.sink()).is_none());
        assert!(lib.imager(Some(&sepia), &mut w.sink()).is_none());
    }
    assert_eq!(w.0.len(), 3, "{:?}", w.0);
    assert!(w.0[0].contains("displacement shader \"dented\"") && w.0[0].contains("bumpy"));
    assert!(w.0[1].contains("volume shader \"smoke\"") && w.0[1].contains("fog"));
    assert!(w.0[2].contains("imager shader \"sepia\"") && w.0[2].contains("background"));
}

#[test]
fn unknown_parameters_of_the_new_kinds_warn_once_with_their_location() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    // "Km" belongs to older bumpy versions, not RISpec 3.2's; second parameter, column 11.
    let b = shader(
        "bumpy",
        &[("amplitude", Value::Float(1.0)), ("Km", Value::Float(2.0))],
        DMat4::IDENTITY,
    );
    let f = shader(
        "fog",
        &[("mindistance", Value::Float(2.0))],
        DMat4::IDENTITY,
    );
    let i = shader("background", &[("Kd", Value::Float(2.0))], DMat4::IDENTITY);
    for _ in 0..2 {
        lib.displacement(Some(&b), &mut w.sink());
        lib.volume(Some(&f), &mut w.sink());
        lib.imager(Some(&i), &mut w.sink());
    }
    assert_eq!(w.0.len(), 3, "{:?}", w.0);
    assert!(
        w.0[0].starts_with("t.rib:1:11:") && w.0[0].contains("\"Km\""),
        "{}",
        w.0[0]
    );
    assert!(w.0[1].starts_with("t.rib:1:10:") && w.0[1].contains("\"mindistance\""));
    assert!(w.0[2].contains("imager shader \"background\" has no parameter \"Kd\""));
}

#[test]
fn a_fog_distance_that_is_not_positive_warns_and_uses_the_default() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let f = shader("fog", &[("distance", Value::Float(0.0))], DMat4::IDENTITY);
    assert!(lib.volume(Some(&f), &mut w.sink()).is_some());
    assert_eq!(w.0.len(), 1);
    assert!(w.0[0].contains("distance 0"));
}

#[test]
fn missing_textures_warn_once_per_name_whichever_shader_asks() {
    let dir = tempfile::tempdir().unwrap();
    let lib = ShaderLibrary::new(shade::TextureSearch::new(Some(dir.path()), None));
    let mut w = Warnings::default();
    let name = Value::String("nowhere".into());
    let shiny = shader(
        "shinymetal",
        &[("texturename", name.clone())],
        DMat4::IDENTITY,
    );
    let painted = shader(
        "paintedplastic",
        &[("texturename", name.clone())],
        DMat4::IDENTITY,
    );
    let bumpy = shader("bumpy", &[("texturename", name)], DMat4::IDENTITY);
    for _ in 0..2 {
        lib.surface(Some(&shiny), &mut w.sink());
        lib.surface(Some(&painted), &mut w.sink());
        lib.displacement(Some(&bumpy), &mut w.sink());
    }
    assert_eq!(w.0.len(), 1, "{:?}", w.0);
    assert!(w.0[0].contains("nowhere") && w.0[0].contains("shinymetal"));
}

#[test]
fn displacementbound_is_scaled_to_camera_space() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let mut attrs = ri::Attributes::default();
    assert_eq!(lib.displacement_bound(&attrs, &mut w.sink()), None);
    // Typed as the RI layer types `Attribute "displacementbound" ...`; located at t.rib:1:10.
    let typed =
        |decl: &str, v: Value| shader("x", &[(decl, v)], DMat4::IDENTITY).params.params[0].clone();
    let mut user = std::collections::BTreeMap::new();
    user.insert(
        "displacementbound:sphere".to_string(),
        typed("float sphere", Value::Float(0.5)),
    );
    attrs.user = Arc::new(user.clone());
    // Object space, scaled by (1, 2, 0.5) and turned to camera: stretched by at most 2.
    attrs.object_to_camera =
        DMat4::from_rotation_z(0.3) * DMat4::from_scale(glam::DVec3::new(1.0, 2.0, 0.5));
    let b = lib.displacement_bound(&attrs, &mut w.sink()).unwrap();
    assert!((b - 1.0).abs() < 1e-6, "{b}");
    // Camera space: as given.
    let space = |s: &str| typed("string coordinatesystem", Value::String(s.into()));
    user.insert("displacementbound:coordinatesystem".into(), space("camera"));
    attrs.user = Arc::new(user.clone());
    assert_eq!(lib.displacement_bound(&attrs, &mut w.sink()), Some(0.5));
    // World space: object → world is the scale, so world → camera is the rotation alone.
    attrs.object_to_world = DMat4::from_scale(glam::DVec3::new(1.0, 2.0, 0.5));
    user.insert("displacementbound:coordinatesystem".into(), space("world"));
    attrs.user = Arc::new(user.clone());
    let b = lib.displacement_bound(&attrs, &mut w.sink()).unwrap();
    assert!((b - 0.5).abs() < 1e-6, "{b}");
    assert!(w.0.is_empty());
    // A space it cannot resolve warns once, at the attribute's location, and reads as object.
    user.insert("displacementbound:coordinatesystem".into(), space("shader"));
    attrs.user = Arc::new(user);
    for _ in 0..2 {
        let b = lib.displacement_bound(&attrs, &mut w.sink()).unwrap();
        assert!((b - 1.0).abs() < 1e-6, "{b}");
    }
    assert_eq!(w.0.len(), 1);
    assert!(w.0[0].starts_with("t.rib:1:10:") && w.0[0].contains("\"shader\""));
}

#[test]
fn an_unknown_light_warns_once_and_lights_nothing() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let spot = light("shadowspot", &[], DMat4::IDENTITY);
    let both = [spot.clone(), spot];
    assert!(lib.lights(&both, &mut w.sink()).is_empty());
    assert!(lib.lights(&both, &mut w.sink()).is_empty());
    assert_eq!(w.0.len(), 1, "{:?}", w.0);
    assert!(w.0[0].contains("\"shadowspot\"") && w.0[0].contains("spotlight"));
}

fn area(name: &str, params: &[(&str, Value)], to_camera: DMat4) -> Arc<ri::Light> {
    let mut l = (*light(name, params, to_camera)).clone();
    l.area = true;
    Arc::new(l)
}

#[test]
fn area_lights_are_approximated_and_say_so_once() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    // "arealight" is a point light at its shader space's origin: (0, 0, 5) here.
    let moved = DMat4::from_translation(glam::DVec3::new(0.0, 0.0, 5.0));
    let a = area("arealight", &[("intensity", Value::Float(8.0))], moved);
    let p = area(
        "pointlight",
        &[("from", floats(&[0.0, 0.0, 3.0]))],
        DMat4::IDENTITY,
    );
    for _ in 0..2 {
        let built = lib.lights(&[a.clone(), p.clone()], &mut w.sink());
        assert_eq!(built.len(), 2);
        // A point at the origin: 8 / 5² from the area light, 1 / 3² from the point light.
        let illum = shade::Illuminance::gather(&built[..1], [&[0.0], &[0.0], &[0.0]]);
        let (mut r, mut g, mut b) = ([0.0], [0.0], [0.0]);
        illum.diffuse([&[0.0], &[0.0], &[1.0]], [&mut r, &mut g, &mut b]);
        assert!((r[0] - 8.0 / 25.0).abs() < 1e-6, "{}", r[0]);
        let illum = shade::Illuminance::gather(&built[1..], [&[0.0], &[0.0], &[0.0]]);
        illum.diffuse([&[0.0], &[0.0], &[1.0]], [&mut r, &mut g, &mut b]);
        assert!((r[0] - 1.0 / 9.0).abs() < 1e-6, "{}", r[0]);
    }
    assert_eq!(w.0.len(), 2, "{:?}", w.0);
    assert!(w.0.iter().all(|m| m.contains("approximated")));
    // Outside an AreaLightSource, "arealight" is not a light.
    assert!(
        lib.lights(&[light("arealight", &[], DMat4::IDENTITY)], &mut w.sink())
            .is_empty()
    );
}

#[test]
fn a_distant_light_with_from_equal_to_to_warns_and_is_dark() {
    let lib = ShaderLibrary::default();
    let mut w = Warnings::default();
    let l = light(
        "distantlight",
        &[
            ("from", floats(&[1.0, 2.0, 3.0])),
            ("to", floats(&[1.0, 2.0, 3.0])),
        ],
        DMat4::IDENTITY,
    );
    let built = lib.lights(&[l], &mut w.sink());
    assert_eq!(built.len(), 1);
    assert_eq!(w.0.len(), 1);
    let illum = shade::Illuminance::gather(&built, [&[0.0], &[0.0], &[1.0]]);
    let (mut r, mut g, mut b) = ([9.0], [9.0], [9.0]);
    illum.diffuse([&[0.0], &[0.0], &[-1.0]], [&mut r, &mut g, &mut b]);
    assert_eq!([r[0], g[0], b[0]], [0.0; 3]);
}

#[test]
fn the_free_functions_build_the_same_shaders() {
    let mut w = Warnings::default();
    let s = shade::surface(Some(&shader("matte", &[], DMat4::IDENTITY)), &mut w.sink());
    assert_eq!(s.name(), "matte");
    assert_eq!(shade::surface(None, &mut w.sink()).name(), "defaultsurface");
    let l = shade::lights(
        &[light("ambientlight", &[], DMat4::IDENTITY)],
        &mut w.sink(),
    );
    assert_eq!(l[0].emission(), shade::Emission::Ambient);
    assert!(w.0.is_empty());
}
