//! A robot's geometry for the 3-D view: the URDF's `<visual>` elements (and, for a body
//! whose visual meshes cannot be found, its `<collision>` ones) as triangles in each
//! body's frame, read once per arm. Boxes, cylinders, capsules and spheres are
//! tessellated; mesh files (STL, COLLADA, OBJ) are read by `mesh-loader`. A file is found
//! among the presets' meshes built into the program, and natively by the search of
//! [`MeshFiles`]: `package://NAME/…` in the folders given for NAME, then in every folder
//! above the URDF's (as `NAME/…`, or as `…` in a folder called NAME); a relative or
//! `file://` name from the URDF's folder; and among the files uploaded with the URDF (the
//! browser), by the most path parts their paths share with the URDF's name.

use std::path::{Path, PathBuf};

use glam::{DMat3, DVec3};
use opspace::algebra::rotation_from_rpy;
use opspace::model::urdf::{Geometry, Visual};

/// The presets' collision meshes, built in (assets/robots/example-robot-data, 420 KB).
const BUILT_IN: &[(&str, &[u8])] = &[
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/link0.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/link0.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/link1.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/link1.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/link2.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/link2.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/link3.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/link3.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/link4.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/link4.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/link5.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/link5.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/link6.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/link6.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/link7.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/link7.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/hand.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/hand.stl"),
    ),
    (
        "package://example-robot-data/robots/panda_description/meshes/collision/finger.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/panda_description/meshes/collision/finger.stl"),
    ),
    (
        "package://example-robot-data/robots/ur_description/meshes/ur5/collision/base.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/ur_description/meshes/ur5/collision/base.stl"),
    ),
    (
        "package://example-robot-data/robots/ur_description/meshes/ur5/collision/shoulder.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/ur_description/meshes/ur5/collision/shoulder.stl"),
    ),
    (
        "package://example-robot-data/robots/ur_description/meshes/ur5/collision/upperarm.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/ur_description/meshes/ur5/collision/upperarm.stl"),
    ),
    (
        "package://example-robot-data/robots/ur_description/meshes/ur5/collision/forearm.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/ur_description/meshes/ur5/collision/forearm.stl"),
    ),
    (
        "package://example-robot-data/robots/ur_description/meshes/ur5/collision/wrist1.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist1.stl"),
    ),
    (
        "package://example-robot-data/robots/ur_description/meshes/ur5/collision/wrist2.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist2.stl"),
    ),
    (
        "package://example-robot-data/robots/ur_description/meshes/ur5/collision/wrist3.stl",
        include_bytes!("../../../assets/robots/example-robot-data/robots/ur_description/meshes/ur5/collision/wrist3.stl"),
    ),
];

/// Where mesh files are looked for: the URDF's folder (natively, when it came from a
/// file) and the folders given for packages (`--package NAME=DIR`).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct MeshFiles {
    /// The folder of the URDF.
    pub urdf_folder: Option<PathBuf>,
    /// Packages by name.
    pub packages: Vec<(String, PathBuf)>,
}

/// Mesh files the user uploaded with a URDF (the browser), by their path in the upload: a
/// file name, or its path from the chosen folder (`arm/meshes/link.stl`).
static UPLOADED: std::sync::Mutex<Vec<(String, Vec<u8>)>> = std::sync::Mutex::new(Vec::new());

/// Keeps `files` (path, bytes) as the uploaded mesh files, in place of the last ones.
pub fn set_uploaded(files: Vec<(String, Vec<u8>)>) {
    if let Ok(mut u) = UPLOADED.lock() {
        *u = files;
    }
}

/// The most characters the kept uploads may take in the browser's storage: an origin's
/// storage holds about 5 M characters, and the session is kept there too.
pub const KEPT_LIMIT: usize = 2 << 20;

/// The most bytes one kept mesh may inflate to when it is read back (storage is user data).
const KEPT_MESH_LIMIT: usize = 64 << 20;

/// The uploaded meshes as one text to keep across a reload: a JSON list of [path, the
/// bytes deflated in base64url]; an empty list when none were uploaded.
///
/// # Errors
/// The text's length (characters) when it is over [`KEPT_LIMIT`].
pub fn kept_uploads() -> Result<String, usize> {
    let u = UPLOADED.lock().map_err(|_| 0usize)?;
    let list: Vec<[String; 2]> = u
        .iter()
        .map(|(path, bytes)| [path.clone(), crate::link::pack(bytes)])
        .collect();
    let text = serde_json::to_string(&list).unwrap_or_default();
    if text.len() > KEPT_LIMIT {
        Err(text.len())
    } else {
        Ok(text)
    }
}

/// Puts back the uploads [`kept_uploads`] wrote; how many meshes.
///
/// # Errors
/// Text that is not such a list, or a mesh that does not read back (nothing is restored).
pub fn restore_uploads(text: &str) -> Result<usize, String> {
    let list: Vec<[String; 2]> =
        serde_json::from_str(text).map_err(|e| format!("kept meshes: {e}"))?;
    let files = list
        .into_iter()
        .map(|[path, packed]| {
            crate::link::unpack(&packed, KEPT_MESH_LIMIT)
                .map(|bytes| (path.clone(), bytes))
                .map_err(|e| format!("kept mesh {path} {e}"))
        })
        .collect::<Result<Vec<_>, _>>()?;
    let n = files.len();
    set_uploaded(files);
    Ok(n)
}

/// The uploaded file for `filename` ([`best_upload`]).
fn uploaded(filename: &str) -> Option<Vec<u8>> {
    let u = UPLOADED.lock().ok()?;
    best_upload(&u, filename).map(|i| u[i].1.clone())
}

/// Which of `files` (path, bytes) is `filename` as a URDF names it: the one whose path
/// ends in the most of its parts (at least its file name; the first of equals). An uploaded
/// folder holds `arm/meshes/visual/link.dae` and `arm/meshes/collision/link.dae`: the URDF's
/// `package://arm/meshes/collision/link.dae` is the second.
fn best_upload(files: &[(String, Vec<u8>)], filename: &str) -> Option<usize> {
    let parts = |p: &str| -> Vec<String> {
        p.split(['/', '\\'])
            .filter(|s| !s.is_empty())
            .map(str::to_owned)
            .collect()
    };
    let want = parts(filename);
    let mut best: Option<(usize, usize)> = None;
    for (i, (path, _)) in files.iter().enumerate() {
        let have = parts(path);
        let common = want
            .iter()
            .rev()
            .zip(have.iter().rev())
            .take_while(|(a, b)| a == b)
            .count();
        if common > 0 && best.is_none_or(|(c, _)| common > c) {
            best = Some((common, i));
        }
    }
    best.map(|(_, i)| i)
}

/// The folders given for packages on the command line (`opspace-app --package NAME=DIR`),
/// set once at start.
pub static PACKAGES: std::sync::OnceLock<Vec<(String, PathBuf)>> = std::sync::OnceLock::new();

impl MeshFiles {
    /// Where the meshes of a URDF called `label` are looked for: the folder of `label`
    /// when it is the path of a file (natively), and the packages of [`PACKAGES`].
    #[must_use]
    pub fn for_urdf(label: Option<&str>) -> Self {
        let urdf_folder = label
            .map(Path::new)
            .filter(|p| cfg!(not(target_arch = "wasm32")) && p.is_file())
            .and_then(|p| p.canonicalize().ok())
            .and_then(|p| p.parent().map(Path::to_path_buf));
        Self {
            urdf_folder,
            packages: PACKAGES.get().cloned().unwrap_or_default(),
        }
    }

    /// The bytes of `filename` as a URDF writes it, `None` where it is nowhere.
    #[must_use]
    pub fn read(&self, filename: &str) -> Option<Vec<u8>> {
        if let Some((_, bytes)) = BUILT_IN.iter().find(|(name, _)| *name == filename) {
            return Some(bytes.to_vec());
        }
        self.candidates(filename)
            .into_iter()
            .find_map(|p| read_file(&p))
            .or_else(|| uploaded(filename))
    }

    /// The paths `filename` may be at, in the order they are tried.
    #[must_use]
    pub fn candidates(&self, filename: &str) -> Vec<PathBuf> {
        let mut out = Vec::new();
        if let Some(rest) = filename.strip_prefix("package://") {
            let (name, inside) = rest.split_once('/').unwrap_or((rest, ""));
            for (package, dir) in &self.packages {
                if package == name {
                    out.push(dir.join(inside));
                }
            }
            let mut folder = self.urdf_folder.as_deref();
            while let Some(f) = folder {
                out.push(f.join(name).join(inside));
                if f.file_name().is_some_and(|n| n == name) {
                    out.push(f.join(inside));
                }
                folder = f.parent();
            }
        } else {
            let path = filename.strip_prefix("file://").unwrap_or(filename);
            let p = Path::new(path);
            if p.is_absolute() {
                out.push(p.to_path_buf());
            } else if let Some(f) = &self.urdf_folder {
                out.push(f.join(p));
            }
        }
        out
    }
}

#[cfg(not(target_arch = "wasm32"))]
fn read_file(p: &Path) -> Option<Vec<u8>> {
    std::fs::read(p).ok()
}

#[cfg(target_arch = "wasm32")]
fn read_file(_: &Path) -> Option<Vec<u8>> {
    None
}

/// A triangle in its body's frame (m) and its colour (red, green, blue in [0, 1]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Triangle {
    /// The corners, counter-clockwise seen from outside.
    pub corners: [DVec3; 3],
    /// Its colour.
    pub rgb: [f32; 3],
}

/// The robot's triangles by body (0 the base, i + 1 joint i's link), and what was not
/// found.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct RobotMeshes {
    /// The triangles of each body, in its frame.
    pub bodies: Vec<Vec<Triangle>>,
    /// Mesh files that could not be found or read (their bodies drawn from their
    /// collision geometry, or as lines).
    pub missing: Vec<String>,
    /// Bodies drawn from their collision geometry.
    pub from_collision: usize,
    /// Each body's box in its frame (lowest and highest corner), `None` without triangles.
    pub boxes: Vec<Option<(DVec3, DVec3)>>,
}

/// The eight corners of the box from `lo` to `hi`.
#[must_use]
pub fn box_corners(lo: DVec3, hi: DVec3) -> [DVec3; 8] {
    std::array::from_fn(|c| {
        let pick = |bit: usize, axis: usize| if c & bit == 0 { lo[axis] } else { hi[axis] };
        DVec3::new(pick(1, 0), pick(2, 1), pick(4, 2))
    })
}

/// The colour of geometry the URDF gives none.
const DEFAULT_RGB: [f32; 3] = [0.72, 0.74, 0.78];

impl RobotMeshes {
    /// The triangles of `visuals` (else, body by body, of `collisions`) for `bodies`
    /// bodies, files read through `files`.
    #[must_use]
    pub fn of(visuals: &[Visual], collisions: &[Visual], bodies: usize, files: &MeshFiles) -> Self {
        let mut out = Self {
            bodies: vec![Vec::new(); bodies],
            ..Self::default()
        };
        let mut cache: Vec<(String, Option<Vec<[DVec3; 3]>>)> = Vec::new();
        let mut load = |filename: &str, missing: &mut Vec<String>| -> Option<Vec<[DVec3; 3]>> {
            if let Some((_, m)) = cache.iter().find(|(n, _)| n == filename) {
                return m.clone();
            }
            let m = files.read(filename).and_then(|b| parse(filename, &b));
            if m.is_none() && !missing.iter().any(|x| x == filename) {
                missing.push(filename.to_owned());
            }
            cache.push((filename.to_owned(), m.clone()));
            m
        };
        for body in 0..bodies {
            let of_body = |v: &&Visual| v.body == body;
            let mut drawn = Vec::new();
            let mut lost = Vec::new();
            for v in visuals.iter().filter(of_body) {
                match triangles(v, &mut |f| load(f, &mut lost)) {
                    Some(t) => drawn.extend(t),
                    None => drawn.clear(),
                }
                if !lost.is_empty() {
                    break;
                }
            }
            if !lost.is_empty() || drawn.is_empty() {
                let mut lost_collision = Vec::new();
                let mut from = Vec::new();
                for c in collisions.iter().filter(of_body) {
                    if let Some(t) = triangles(c, &mut |f| load(f, &mut lost_collision)) {
                        from.extend(t);
                    }
                }
                if lost_collision.is_empty() && !from.is_empty() {
                    drawn = from;
                    out.from_collision += 1;
                    lost.clear();
                } else {
                    drawn.clear();
                    lost.extend(lost_collision);
                }
            }
            for f in lost {
                if !out.missing.contains(&f) {
                    out.missing.push(f);
                }
            }
            out.boxes
                .push(drawn.iter().flat_map(|t| t.corners).fold(None, |b, p| {
                    Some(b.map_or((p, p), |(lo, hi): (DVec3, DVec3)| (lo.min(p), hi.max(p))))
                }));
            out.bodies[body] = drawn;
        }
        out
    }

    /// How many triangles in all.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.bodies.iter().map(Vec::len).sum()
    }

    /// The corners of each body's box at the configuration `k` (m, root frame): what a
    /// view that frames the robot must hold.
    #[must_use]
    pub fn corners(&self, k: &opspace::dynamics::chain::Kinematics) -> Vec<DVec3> {
        let mut out = Vec::new();
        for (body, b) in self.boxes.iter().enumerate() {
            if let Some((lo, hi)) = b {
                let (r, o) = body_frame(k, body);
                out.extend(box_corners(*lo, *hi).map(|c| o + r * c));
            }
        }
        out
    }
}

/// The triangles of one geometry in its body's frame, `None` when its mesh is missing.
fn triangles(
    v: &Visual,
    load: &mut dyn FnMut(&str) -> Option<Vec<[DVec3; 3]>>,
) -> Option<Vec<Triangle>> {
    let rotation = rotation_from_rpy(v.origin.rpy);
    let origin = DVec3::from_array(v.origin.xyz);
    let raw: Vec<[DVec3; 3]> = match &v.geometry {
        Geometry::Box(size) => box_triangles(DVec3::from_array(*size)),
        Geometry::Cylinder { radius, length } => capsule_triangles(*radius, *length, false),
        Geometry::Capsule { radius, length } => capsule_triangles(*radius, *length, true),
        Geometry::Sphere(r) => capsule_triangles(*r, 0.0, true),
        Geometry::Mesh { filename, scale } => {
            let s = DVec3::from_array(*scale);
            load(filename)?
                .into_iter()
                .map(|t| t.map(|p| p * s))
                .collect()
        }
    };
    let rgb = v
        .rgba
        .map_or(DEFAULT_RGB, |c| [c[0] as f32, c[1] as f32, c[2] as f32]);
    Some(
        raw.into_iter()
            .filter(|t| t.iter().all(|p| p.is_finite()))
            .map(|t| Triangle {
                corners: t.map(|p| origin + rotation * p),
                rgb,
            })
            .collect(),
    )
}

/// A mesh file's triangles (m), by its extension; `None` if it does not parse.
fn parse(filename: &str, bytes: &[u8]) -> Option<Vec<[DVec3; 3]>> {
    let lower = filename.to_ascii_lowercase();
    let scene = if lower.ends_with(".stl") {
        mesh_loader::stl::from_slice(bytes).ok()?
    } else if lower.ends_with(".dae") {
        mesh_loader::collada::from_slice(bytes).ok()?
    } else if lower.ends_with(".obj") {
        mesh_loader::obj::from_slice(bytes, None, |_| {
            Err::<Vec<u8>, _>(std::io::Error::other("no material files"))
        })
        .ok()?
    } else {
        return None;
    };
    let mut out = Vec::new();
    for m in &scene.meshes {
        for f in &m.faces {
            let corner = |k: usize| {
                m.vertices
                    .get(f[k] as usize)
                    .map(|v| DVec3::new(f64::from(v[0]), f64::from(v[1]), f64::from(v[2])))
            };
            if let (Some(a), Some(b), Some(c)) = (corner(0), corner(1), corner(2)) {
                out.push([a, b, c]);
            }
        }
    }
    (!out.is_empty()).then_some(out)
}

/// A box of `size` centred on the origin: 12 triangles, outward.
fn box_triangles(size: DVec3) -> Vec<[DVec3; 3]> {
    let h = 0.5 * size;
    let mut out = Vec::with_capacity(12);
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            let n = DVec3::from_array(std::array::from_fn(|k| if k == axis { sign } else { 0.0 }));
            let u = DVec3::from_array(std::array::from_fn(|k| {
                if k == (axis + 1) % 3 {
                    1.0
                } else {
                    0.0
                }
            }));
            let w = n.cross(u);
            let corner = |a: f64, b: f64| (n + a * u + b * w) * h;
            let (p, q, r, s) = (
                corner(-1.0, -1.0),
                corner(1.0, -1.0),
                corner(1.0, 1.0),
                corner(-1.0, 1.0),
            );
            out.push([p, q, r]);
            out.push([p, r, s]);
        }
    }
    out
}

/// A cylinder (or, with `caps_round`, a capsule; with `length` 0 a sphere) along z,
/// centred on the origin, 24 segments around.
fn capsule_triangles(radius: f64, length: f64, caps_round: bool) -> Vec<[DVec3; 3]> {
    const AROUND: usize = 24;
    const RINGS: usize = 6;
    let ring = |z: f64, r: f64| -> Vec<DVec3> {
        (0..AROUND)
            .map(|k| {
                let a = std::f64::consts::TAU * k as f64 / AROUND as f64;
                DVec3::new(r * a.cos(), r * a.sin(), z)
            })
            .collect()
    };
    // Rings from the bottom to the top, then a point at each end.
    let half = 0.5 * length;
    let mut rings: Vec<Vec<DVec3>> = Vec::new();
    if caps_round {
        for i in 1..=RINGS {
            let t = std::f64::consts::FRAC_PI_2 * (1.0 - i as f64 / RINGS as f64);
            rings.push(ring(-half - radius * t.sin(), radius * t.cos()));
        }
        for i in 0..RINGS {
            let t = std::f64::consts::FRAC_PI_2 * i as f64 / RINGS as f64;
            rings.push(ring(half + radius * t.sin(), radius * t.cos()));
        }
    } else {
        rings.push(ring(-half, radius));
        rings.push(ring(half, radius));
    }
    let bottom = DVec3::new(0.0, 0.0, -half - if caps_round { radius } else { 0.0 });
    let top = DVec3::new(0.0, 0.0, half + if caps_round { radius } else { 0.0 });
    let mut out = Vec::new();
    for k in 0..AROUND {
        let j = (k + 1) % AROUND;
        out.push([bottom, rings[0][j], rings[0][k]]);
        for w in rings.windows(2) {
            out.push([w[0][k], w[0][j], w[1][j]]);
            out.push([w[0][k], w[1][j], w[1][k]]);
        }
        let last = &rings[rings.len() - 1];
        out.push([top, last[k], last[j]]);
    }
    out
}

/// The frame of `body` at the configuration `k` describes: the base's is the root frame.
#[must_use]
pub fn body_frame(k: &opspace::dynamics::chain::Kinematics, body: usize) -> (DMat3, DVec3) {
    match body.checked_sub(1) {
        Some(i) if i < k.dof => (k.link_rotations[i], k.link_origins[i]),
        _ => (DMat3::IDENTITY, DVec3::ZERO),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use opspace::model::urdf::import;
    use opspace::model::ToolTask;

    const PANDA: &str = include_str!("../../../assets/robots/panda/panda.urdf");

    #[test]
    fn kept_uploads_read_back_as_they_were_and_a_broken_text_restores_nothing() {
        let stl = include_bytes!("../../../tests/fixtures/test_arm/meshes/link.stl").to_vec();
        set_uploaded(vec![("test_arm/meshes/link.stl".to_owned(), stl.clone())]);
        let text = kept_uploads().unwrap();
        // The binary STL deflates: the kept text is smaller than the file.
        assert!(text.len() < stl.len(), "{} of {}", text.len(), stl.len());
        set_uploaded(Vec::new());
        assert_eq!(restore_uploads(&text), Ok(1));
        assert_eq!(
            uploaded("package://test_arm/meshes/link.stl"),
            Some(stl.clone())
        );
        for broken in ["", "[[\"a.stl\", \"!!\"]]", "{\"x\": 1}"] {
            assert!(restore_uploads(broken).is_err(), "{broken}");
        }
        // What was there stays.
        assert_eq!(uploaded("package://test_arm/meshes/link.stl"), Some(stl));
        set_uploaded(Vec::new());
    }

    #[test]
    fn an_uploaded_folders_mesh_is_the_one_whose_path_ends_as_the_urdf_names_it() {
        let files: Vec<(String, Vec<u8>)> = [
            "arm/meshes/visual/link.dae",
            "arm/meshes/collision/link.dae",
            "arm/other/link.stl",
            "arm/meshes/link.stl",
            "base.stl",
        ]
        .iter()
        .map(|p| ((*p).to_owned(), Vec::new()))
        .collect();
        let pick = |name: &str| best_upload(&files, name).map(|i| files[i].0.as_str());
        assert_eq!(
            pick("package://arm/meshes/collision/link.dae"),
            Some("arm/meshes/collision/link.dae")
        );
        assert_eq!(
            pick("package://arm/meshes/visual/link.dae"),
            Some("arm/meshes/visual/link.dae")
        );
        assert_eq!(
            pick("package://arm/meshes/link.stl"),
            Some("arm/meshes/link.stl")
        );
        // Files chosen one by one have no folder: the name alone, the first of equals.
        assert_eq!(pick("package://robot/meshes/base.stl"), Some("base.stl"));
        assert_eq!(
            pick("file:///x/y/link.dae"),
            Some("arm/meshes/visual/link.dae")
        );
        assert_eq!(pick("package://arm/meshes/gone.stl"), None);
    }

    #[test]
    fn the_panda_is_drawn_from_its_built_in_collision_meshes() {
        let got = import(PANDA, None, ToolTask::position()).unwrap();
        let m = RobotMeshes::of(&got.visuals, &got.collisions, 8, &MeshFiles::default());
        // Its visual COLLADA files are not built in: every body falls back.
        assert_eq!(m.from_collision, 8);
        assert!(m.missing.is_empty(), "{:?}", m.missing);
        // The nine meshes the collision elements name (2 332 triangles in the ten files
        // less the finger's 32, which only the visuals use) and each finger's four boxes.
        assert_eq!(m.triangles(), 2332 - 32 + 2 * 4 * 12);
    }

    #[test]
    fn a_package_is_found_above_the_urdf_and_by_name() {
        let dir = std::env::temp_dir().join(format!("opspace-meshes-{}", std::process::id()));
        let urdf_folder = dir.join("robots").join("arm").join("urdf");
        std::fs::create_dir_all(&urdf_folder).unwrap();
        std::fs::create_dir_all(dir.join("my_pkg").join("meshes")).unwrap();
        std::fs::write(
            dir.join("my_pkg").join("meshes").join("cube.obj"),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        let files = MeshFiles {
            urdf_folder: Some(urdf_folder.clone()),
            packages: Vec::new(),
        };
        let bytes = files.read("package://my_pkg/meshes/cube.obj").unwrap();
        assert_eq!(
            parse("cube.obj", &bytes).unwrap(),
            vec![[DVec3::ZERO, DVec3::X, DVec3::Y]]
        );
        assert!(files.read("package://other/meshes/cube.obj").is_none());
        let named = MeshFiles {
            urdf_folder: None,
            packages: vec![("other".to_owned(), dir.join("my_pkg"))],
        };
        assert!(named.read("package://other/meshes/cube.obj").is_some());
        // A relative name is read from the URDF's folder.
        std::fs::write(
            urdf_folder.join("tri.obj"),
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n",
        )
        .unwrap();
        assert!(files.read("tri.obj").is_some());
    }

    #[test]
    fn primitives_are_closed_and_outward() {
        for tris in [
            box_triangles(DVec3::new(0.2, 0.4, 0.6)),
            capsule_triangles(0.1, 0.5, false),
            capsule_triangles(0.1, 0.5, true),
            capsule_triangles(0.3, 0.0, true),
        ] {
            // Outward: the signed volume by the divergence theorem is positive.
            let volume: f64 = tris.iter().map(|[a, b, c]| a.dot(b.cross(*c)) / 6.0).sum();
            assert!(volume > 0.0, "{volume}");
        }
        let v: f64 = box_triangles(DVec3::new(0.2, 0.4, 0.6))
            .iter()
            .map(|[a, b, c]| a.dot(b.cross(*c)) / 6.0)
            .sum();
        assert!((v - 0.048).abs() < 1e-12, "{v}");
    }
}
