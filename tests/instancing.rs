//! Instancing and cylinders (issue #18, item 5): Mitsuba's `shapegroup` and `instance` through
//! the two-level BVH (`accel::two_level`), and its `cylinder`, in both scene formats.

mod common;

use common::Rng;
use snell::accel::Accel;
use snell::geometry::Ray;
use snell::shapes::{Instance, PrimitiveId, ShapeGroup, Shapes, TriangleMesh};
use snell::Vec3;
use std::path::PathBuf;
use std::process::Command;

#[test]
fn instancing_agrees_with_mitsuba() {
    common::check_feature_scene("instancing");
}

/// A bumpy closed mesh of `2 n^2` triangles around the origin, with vertex normals and
/// texture coordinates, of material 1.
fn blob(n: usize) -> TriangleMesh {
    let (mut positions, mut normals, mut uvs, mut indices) = (vec![], vec![], vec![], vec![]);
    for i in 0..=n {
        for j in 0..=n {
            let (u, v) = (j as f32 / n as f32, i as f32 / n as f32);
            let (theta, phi) = (v * std::f32::consts::PI, u * std::f32::consts::TAU);
            let d = Vec3::new(
                theta.sin() * phi.cos(),
                theta.cos(),
                theta.sin() * phi.sin(),
            );
            let r = 1.0 + 0.15 * (5.0 * phi).sin() * (3.0 * theta).sin();
            positions.push(d * r);
            normals.push(d);
            uvs.push(glam::Vec2::new(u, v));
        }
    }
    let at = |i: usize, j: usize| (i * (n + 1) + j) as u32;
    for i in 0..n {
        for j in 0..n {
            indices.push([at(i, j), at(i, j + 1), at(i + 1, j + 1)]);
            indices.push([at(i, j), at(i + 1, j + 1), at(i + 1, j)]);
        }
    }
    TriangleMesh {
        positions,
        indices,
        normals,
        uvs,
        material: 1,
        ..TriangleMesh::default()
    }
}

/// Bytes of a mesh's own buffers.
fn mesh_bytes(m: &TriangleMesh) -> usize {
    m.positions.len() * 12 + m.indices.len() * 12 + m.normals.len() * 12 + m.uvs.len() * 8
}

/// A thousand instances of a 5000-triangle mesh: the BVH reports the group's triangles stored
/// once (its memory is the group's tree plus a few bytes an instance), and every ray's hit
/// (distance, point, normals, uv, material, which copy) equals that of the flattened scene,
/// the same mesh transformed into world space a thousand times.
#[test]
fn a_thousand_instances_cost_one_mesh_and_hit_as_the_flattened_scene() {
    let mut rng = Rng::new(18);
    let mesh = blob(50);
    let mut group = Shapes::default();
    group.meshes.push(mesh.clone());
    let mut shapes = Shapes::default();
    shapes
        .groups
        .push(ShapeGroup::new("blob".into(), group).unwrap());
    let mut flat = Shapes::default();
    let mut transforms = Vec::new();
    for k in 0..1000 {
        let (x, y, z) = ((k % 10) as f32, ((k / 10) % 10) as f32, (k / 100) as f32);
        let m = glam::Mat4::from_translation(Vec3::new(x, y, z) * 3.0 + rng.in_cube(0.3))
            * glam::Mat4::from_axis_angle(rng.dir(), rng.range(0.0, 6.0))
            * glam::Mat4::from_scale(Vec3::new(
                rng.range(0.5, 1.2),
                rng.range(0.5, 1.2),
                rng.range(0.5, 1.2),
            ));
        shapes.instances.push(Instance::new(0, &m).unwrap());
        let inverse_transpose = glam::Mat3::from_mat4(m).inverse().transpose();
        flat.meshes.push(TriangleMesh {
            positions: mesh
                .positions
                .iter()
                .map(|&p| m.transform_point3(p))
                .collect(),
            // not renormalised: interpolated, they then give the transformed interpolated
            // normal, which is what an instance's normal is (Mitsuba's too)
            normals: mesh
                .normals
                .iter()
                .map(|&n| inverse_transpose * n)
                .collect(),
            ..mesh.clone()
        });
        transforms.push(m);
    }
    let two_level = Accel::build(&shapes);
    let flattened = Accel::build(&flat);
    assert!(matches!(two_level, Accel::TwoLevel(_)) && matches!(flattened, Accel::Bvh(_)));
    let Accel::TwoLevel(t) = &two_level else {
        unreachable!()
    };
    let group_bytes = t.groups[0].bytes(&shapes.groups[0].shapes);
    let (inst_bytes, flat_bytes) = (two_level.bytes(&shapes), flattened.bytes(&flat));
    let per_instance = (inst_bytes - group_bytes) as f64 / 1000.0;
    let meshes_inst = mesh_bytes(&mesh);
    let meshes_flat: usize = flat.meshes.iter().map(mesh_bytes).sum();
    eprintln!(
        "1000 instances of {} triangles: BVH {inst_bytes} bytes (the group's tree {group_bytes}, \
         {per_instance:.0} bytes an instance) against {flat_bytes} flattened ({:.0}x); \
         mesh buffers {meshes_inst} against {meshes_flat}",
        mesh.len(),
        flat_bytes as f64 / inst_bytes as f64
    );
    // the triangles are in the structure once: the group's tree is a thousandth of the
    // flattened one, and each instance adds its transforms and its share of the top tree
    let ratio = flat_bytes as f64 / group_bytes as f64;
    assert!((900.0..1100.0).contains(&ratio), "{ratio}");
    assert!(per_instance < 256.0, "{per_instance} bytes an instance");

    let (mut hits, mut misses, mut differ) = (0, 0, 0);
    // worst differences: distance along the ray (in world units), point and normals over all
    // equal hits, and the distance over those that are not grazing (|cos| > 0.1), where the
    // round-off of the triangle's plane is not magnified by 1 / cos
    let (mut worst_t, mut worst_t_steep, mut worst_p, mut worst_n) = (0f32, 0f32, 0f32, 0f32);
    for _ in 0..20_000 {
        // from anywhere around the block of instances towards one of them
        let o = Vec3::splat(13.5) + rng.in_cube(20.0);
        let target =
            transforms[(rng.f() * 1000.0) as usize % 1000].transform_point3(rng.in_cube(1.0));
        let ray = Ray::new(o, target - o);
        let (a, b) = (
            two_level.intersect(&shapes, &ray),
            flattened.intersect(&flat, &ray),
        );
        let (a, b) = match (a, b) {
            (None, None) => {
                misses += 1;
                continue;
            }
            (Some(a), Some(b)) => (a, b),
            _ => {
                differ += 1;
                continue;
            }
        };
        let PrimitiveId::Instanced { instance, prim } = a.prim else {
            panic!("{:?}", a.prim)
        };
        let PrimitiveId::Triangle { mesh: copy, index } = b.prim else {
            panic!("{:?}", b.prim)
        };
        if instance != copy
            || shapes.groups[0].decode(prim) != (PrimitiveId::Triangle { mesh: 0, index })
        {
            // a ray through a shared edge or a grazing one may take the neighbour
            differ += 1;
            continue;
        }
        hits += 1;
        let (sa, sb) = (shapes.surface(&ray, &a, true), flat.surface(&ray, &b, true));
        let dt = (sa.t - sb.t).abs() * ray.dir.length();
        worst_t = worst_t.max(dt);
        if ray.dir.normalize().dot(sb.geo_normal).abs() > 0.1 {
            worst_t_steep = worst_t_steep.max(dt);
        }
        worst_p = worst_p.max((sa.point - sb.point).length());
        worst_n = worst_n
            .max((sa.geo_normal - sb.geo_normal).length())
            .max((sa.shading_normal - sb.shading_normal).length());
        assert!((sa.uv - sb.uv).length() < 1e-4, "{:?} {:?}", sa.uv, sb.uv);
        assert!((sa.dpdu - sb.dpdu).length() <= 1e-3 * sb.dpdu.length().max(1.0));
        assert_eq!(sa.material, sb.material);
        assert_eq!(
            two_level.occluded(&shapes, &ray),
            flattened.occluded(&flat, &ray)
        );
    }
    eprintln!(
        "{hits} equal hits, {misses} misses in both, {differ} differing (an edge or a graze); \
         worst distance {worst_t:.1e} ({worst_t_steep:.1e} not grazing), point {worst_p:.1e}, \
         normal {worst_n:.1e}"
    );
    assert!(hits > 15_000, "{hits}");
    assert!(differ * 1000 <= hits, "{differ} of {hits} differ");
    assert!(worst_t_steep < 1e-4 && worst_t < 1e-3 && worst_p < 1e-3 && worst_n < 1e-3);
}

/// Mitsuba 3.9.1's cylinder hit by 64 rays (`tests/refs/cylinder_hits.py`): the same distance,
/// point, normal, uv and derivatives; and a direct check of the analytic surface
/// |(p - p0) x a| = r, 0 <= (p - p0) . a <= length for random rays.
#[test]
fn cylinder_hits_equal_mitsubas() {
    use snell::shapes::Cylinder;
    let axis = Vec3::new(0.3, 1.0, 0.2).normalize();
    let to_world = glam::Mat4::from_translation(Vec3::new(0.5, 0.2, -0.3))
        * glam::Mat4::from_axis_angle(axis, 40f32.to_radians())
        * glam::Mat4::from_scale(Vec3::splat(1.7));
    let (p0, p1) = (Vec3::new(0.2, -0.1, 0.3), Vec3::new(-0.4, 0.9, 1.1));
    let c = Cylinder::new(&to_world, p0, p1, 0.35, false).unwrap();
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/refs/cylinder_hits.txt");
    let text = std::fs::read_to_string(path).unwrap();
    let v3 = |v: &[f32]| Vec3::new(v[0], v[1], v[2]);
    let mut n = 0;
    for line in text.lines() {
        let v: Vec<f32> = line.split(' ').map(|x| x.parse().unwrap()).collect();
        let ray = Ray::new(v3(&v[0..]), v3(&v[3..]));
        let t = c.intersect(&ray).expect("a hit");
        assert!((t - v[6]).abs() < 1e-5 * v[6].max(1.0), "t {t} {}", v[6]);
        let s = c.surface(&ray, t, true);
        assert!(
            (s.point - v3(&v[7..])).length() < 1e-5,
            "{:?} {:?}",
            s.point,
            &v[7..10]
        );
        assert!((s.normal - v3(&v[10..])).length() < 1e-5);
        assert!((s.uv - glam::Vec2::new(v[13], v[14])).length() < 1e-5);
        assert!(
            (s.dpdu - v3(&v[15..])).length() < 1e-4,
            "{:?} {:?}",
            s.dpdu,
            &v[15..18]
        );
        assert!((s.dpdv - v3(&v[18..])).length() < 1e-5);
        n += 1;
    }
    assert_eq!(n, 64);
    // analytic: the world-space axis and radius
    let (w0, w1) = (to_world.transform_point3(p0), to_world.transform_point3(p1));
    let (a, length, r) = ((w1 - w0).normalize(), (w1 - w0).length(), 0.35f64 * 1.7);
    let mut rng = Rng::new(5);
    let mut hits = 0;
    for _ in 0..10_000 {
        let o = (w0 + w1) * 0.5 + rng.in_cube(2.0);
        let d = rng.dir();
        // the roots of |(o + t d - w0) x a|^2 = r^2, in f64
        let (o64, d64, a64) = ((o - w0).as_dvec3(), d.as_dvec3(), a.as_dvec3());
        let (oc, dc) = (o64.cross(a64), d64.cross(a64));
        let (qa, qb, qc) = (dc.dot(dc), 2.0 * oc.dot(dc), oc.dot(oc) - r.powi(2));
        let disc = qb * qb - 4.0 * qa * qc;
        let want = if disc < 0.0 {
            None
        } else {
            [
                (-qb - disc.sqrt()) / (2.0 * qa),
                (-qb + disc.sqrt()) / (2.0 * qa),
            ]
            .into_iter()
            .find(|&t| {
                let z = (o64 + t * d64).dot(a64);
                t > 1e-6 && (0.0..=length as f64).contains(&z)
            })
        };
        let got = c.intersect(&Ray::new(o, d));
        match (got, want) {
            (Some(g), Some(w)) => {
                assert!((g as f64 - w).abs() < 1e-4 * w.max(1.0), "{g} {w}");
                hits += 1;
            }
            (None, None) => {}
            // a graze or an end circle, within round-off
            (g, w) => panic!("{g:?} {w:?} from {o:?} along {d:?}"),
        }
    }
    assert!(hits > 1000, "{hits}");
}

const SENSOR: &str = r#"<sensor type="perspective">
        <transform name="to_world"><lookat origin="0, 0, 8" target="0, 0, 0" up="0, 1, 0"/></transform>
        <film type="hdrfilm"><integer name="width" value="32"/><integer name="height" value="24"/></film>
    </sensor>"#;

/// A sphere and a cylinder in a group, instanced twice, in a Mitsuba scene and a TOML one,
/// against the same shapes placed directly: every ray's hit is the same.
#[test]
fn both_formats_instance_as_shapes_placed_directly() {
    let xml_group = format!(
        r#"<scene version="3.0.0">{SENSOR}
    <bsdf type="diffuse" id="grey"/>
    <shape type="shapegroup" id="g">
        <shape type="sphere"><float name="radius" value="0.5"/><ref id="grey"/></shape>
        <shape type="cylinder"><point name="p0" value="1, 0, 0"/><point name="p1" value="1, 1, 0"/>
            <float name="radius" value="0.3"/><ref id="grey"/></shape>
    </shape>
    <shape type="instance"><ref id="g"/><transform name="to_world"><translate x="-1.5"/></transform></shape>
    <shape type="instance"><ref id="g"/><transform name="to_world"><rotate z="1" angle="30"/><scale value="1.5"/><translate x="1.5"/></transform></shape>
</scene>"#
    );
    let toml_group = r#"
[camera]
eye = [0, 0, 8]
look_at = [0, 0, 0]
fov = 40
[[groups]]
id = "g"
[[groups.shapes]]
type = "sphere"
radius = 0.5
[[groups.shapes]]
type = "cylinder"
p0 = [1, 0, 0]
p1 = [1, 1, 0]
radius = 0.3
[[shapes]]
type = "instance"
group = "g"
transform = [{ translate = [-1.5, 0, 0] }]
[[shapes]]
type = "instance"
group = "g"
transform = [{ rotate = [0, 0, 1, 30] }, { scale = [1.5, 1.5, 1.5] }, { translate = [1.5, 0, 0] }]
"#;
    let direct = r#"
[camera]
eye = [0, 0, 8]
look_at = [0, 0, 0]
fov = 40
[[shapes]]
type = "sphere"
radius = 0.5
transform = [{ translate = [-1.5, 0, 0] }]
[[shapes]]
type = "cylinder"
p0 = [1, 0, 0]
p1 = [1, 1, 0]
radius = 0.3
transform = [{ translate = [-1.5, 0, 0] }]
[[shapes]]
type = "sphere"
radius = 0.5
transform = [{ rotate = [0, 0, 1, 30] }, { scale = [1.5, 1.5, 1.5] }, { translate = [1.5, 0, 0] }]
[[shapes]]
type = "cylinder"
p0 = [1, 0, 0]
p1 = [1, 1, 0]
radius = 0.3
transform = [{ rotate = [0, 0, 1, 30] }, { scale = [1.5, 1.5, 1.5] }, { translate = [1.5, 0, 0] }]
"#;
    let dir = temp_dir("formats");
    let load = |name: &str, text: &str| {
        let path = dir.join(name);
        std::fs::write(&path, text).unwrap();
        snell::formats::load_scene(&path).unwrap().scene
    };
    let scenes = [load("g.xml", &xml_group), load("g.toml", toml_group)];
    let direct = load("d.toml", direct);
    assert_eq!(scenes[0].shapes.instances.len(), 2);
    let mut rng = Rng::new(7);
    let mut hits = 0;
    for _ in 0..5000 {
        let o = rng.in_cube(4.0) + Vec3::new(0.0, 0.0, 4.0);
        let ray = Ray::new(o, rng.in_cube(2.0) - o);
        let want = direct.intersect(&ray);
        for s in &scenes {
            let got = s.intersect(&ray);
            assert_eq!(got.is_some(), want.is_some(), "{ray:?}");
            if let (Some(g), Some(w)) = (got, want) {
                assert!((g.t - w.t).abs() < 1e-4 * w.t, "{} {}", g.t, w.t);
                assert!((g.point - w.point).length() < 1e-4);
                assert!((g.geo_normal - w.geo_normal).length() < 1e-4);
                hits += 1;
            }
        }
    }
    assert!(hits > 1000, "{hits}");
}

fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("snell-inst-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Renders the scene `text` written to `file` with the command line: exit status 2, the
/// message at `file:line:col`, and no image written.
fn check_error(name: &str, file: &str, text: &str, line: usize, col: usize, message: &str) {
    let dir = temp_dir(name);
    let path = dir.join(file);
    std::fs::write(&path, text).unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_snell"))
        .args(["render", "--quiet"])
        .arg(&path)
        .arg("-o")
        .arg(dir.join("out.exr"))
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{name}: {stderr}");
    let at = format!("{file}:{line}:{col}: ");
    assert!(stderr.contains(&at), "{name}: expected `{at}` in\n{stderr}");
    assert!(
        stderr.contains(message),
        "{name}: expected `{message}` in\n{stderr}"
    );
    assert!(
        !dir.join("out.exr").exists(),
        "{name}: an image was written"
    );
}

fn xml(body: &str) -> String {
    format!("<scene version=\"3.0.0\">\n{SENSOR}\n{body}</scene>\n")
}

const GROUP: &str =
    "    <shape type=\"shapegroup\" id=\"g\">\n        <shape type=\"sphere\"/>\n    </shape>\n";

#[test]
fn a_singular_instance_transform_is_an_error() {
    let text = xml(&format!("{GROUP}    <shape type=\"instance\"><ref id=\"g\"/>\n        <transform name=\"to_world\"><scale x=\"0\"/></transform></shape>\n"));
    check_error(
        "singular",
        "s.xml",
        &text,
        10,
        9,
        "the transform must be finite and invertible",
    );
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[[groups]]\nid = \"g\"\n[[groups.shapes]]\ntype = \"sphere\"\n[[shapes]]\ntype = \"instance\"\ngroup = \"g\"\ntransform = [{ scale = [1, 0, 1] }]\n";
    check_error(
        "singular_toml",
        "s.toml",
        toml,
        12,
        13,
        "the transform must be finite and invertible",
    );
}

#[test]
fn an_instance_of_an_unknown_id_is_an_error() {
    let text = xml(&format!(
        "{GROUP}    <shape type=\"instance\"><ref id=\"nope\"/></shape>\n"
    ));
    check_error(
        "unknown",
        "s.xml",
        &text,
        9,
        37,
        "<ref id=\"nope\"> refers to no element with that id",
    );
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[[groups]]\nid = \"g\"\n[[groups.shapes]]\ntype = \"sphere\"\n[[shapes]]\ntype = \"instance\"\ngroup = \"nope\"\n";
    check_error(
        "unknown_toml",
        "s.toml",
        toml,
        11,
        9,
        "unknown group `nope` (the file defines: g)",
    );
}

/// Mitsuba 3.9.1 refuses emitters in a shapegroup ("Instancing of emitters is not supported",
/// src/render/shapegroup.cpp), and nested instancing.
#[test]
fn an_emitter_or_an_instance_in_a_shapegroup_is_an_error() {
    let text = xml("    <shape type=\"shapegroup\" id=\"g\">\n        <shape type=\"sphere\">\n            <emitter type=\"area\"><rgb name=\"radiance\" value=\"1, 1, 1\"/></emitter>\n        </shape>\n    </shape>\n");
    check_error(
        "emitter",
        "s.xml",
        &text,
        8,
        13,
        "instancing of emitters is not supported",
    );
    let text = xml(&format!("{GROUP}    <shape type=\"shapegroup\" id=\"h\">\n        <shape type=\"instance\"><ref id=\"g\"/></shape>\n    </shape>\n"));
    check_error(
        "nested",
        "s.xml",
        &text,
        10,
        22,
        "nested instancing is not permitted",
    );
    let toml = "[camera]\neye = [0, 0, 5]\nlook_at = [0, 0, 0]\nfov = 40\n[materials.lamp]\ntype = \"diffuse\"\nemission = [1, 1, 1]\n[[groups]]\nid = \"g\"\n[[groups.shapes]]\ntype = \"sphere\"\nmaterial = \"lamp\"\n";
    check_error(
        "emitter_toml",
        "s.toml",
        toml,
        11,
        8,
        "instancing of emitters is not supported",
    );
}

/// An emissive cylinder (sampled by area) lighting a two-sided diffuse one on a floor,
/// against Mitsuba 3.9.1's render at 256 spp (`tests/refs/cylinder_light.py`): channel means
/// within 1%.
#[test]
fn a_cylinder_light_renders_as_mitsubas() {
    let refs = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/refs");
    let loaded = snell::formats::load_scene(&refs.join("cylinder_light.xml")).unwrap();
    let image = snell::render::render(&loaded.scene, &loaded.settings, &|| {}).image;
    let reference = snell::film::read_exr(&refs.join("cylinder_light.exr")).unwrap();
    let c = snell::film::compare(&image, &reference, 16);
    eprintln!(
        "cylinder light: means {:?} of Mitsuba's",
        c.mean / c.reference_mean
    );
    assert!(c.mean_deviation < 0.01, "{}", c.mean_deviation);
}
