//! glTF 2.0 (`.gltf` JSON with `.bin`/image companions or data URIs) and GLB. The `gltf`
//! crate parses and validates the JSON (and splits a GLB into its chunks); the accessors are
//! read here, each one's view, stride, component type and byte range checked against the
//! buffer before a byte is read (the crate's reader asserts these only in debug builds).
//!
//! Read: every node of the default scene (or of every scene, if none is default), under its
//! world transform, each node with a mesh one part; triangle primitives (lists, strips and
//! fans) with `POSITION`, `NORMAL` (by the inverse transpose), `TEXCOORD_0` and `COLOR_0`;
//! materials with their base colour factor and their base colour, normal and emissive texture
//! names; images inside the file returned with their bytes. A node transform that mirrors
//! reverses winding, as the spec says.
//! Write ([`write_glb`]): one node, one mesh, a primitive per run of triangles with one
//! material (so triangle ids survive), vertices split where a position has several UVs or
//! normals, base colour textures embedded when the caller supplies their bytes.

use super::builder::Builder;
use super::{mirrors, placed_normal, placed_positions, Image};
use crate::error::{Error, Result};
use crate::mesh::{Material, Mesh, TextureMaps};
use crate::obj::MaterialLibraries;
use crate::progress::{Progress, ProgressStage};
use ahash::AHashMap as HashMap;
use base64::Engine as _;
use glam::{DMat4, Vec3};
use gltf::accessor::{DataType, Dimensions};
use gltf::mesh::{Mode, Semantic};
use std::borrow::Cow;

fn bad(message: impl Into<String>) -> Error {
    Error::Format { format: "glTF", message: message.into() }
}

/// The GLB container checked with byte offsets before the crate sees it: magic, version,
/// declared length, and each chunk header inside the file.
fn check_glb(b: &[u8]) -> Result<()> {
    let word = |at: usize| b.get(at..at + 4).map(|s| u32::from_le_bytes([s[0], s[1], s[2], s[3]]) as usize);
    let (Some(version), Some(length)) = (word(4), word(8)) else {
        return Err(Error::at_offset(b.len(), "the file ends inside the 12-byte GLB header"));
    };
    if version != 2 {
        return Err(Error::at_offset(4, format!("GLB version {version}; only glTF 2.0 is read")));
    }
    if length > b.len() {
        return Err(Error::at_offset(b.len(), format!("GLB header says {length} bytes but the file has {}", b.len())));
    }
    let mut at = 12;
    let mut chunk = 0;
    while at < length {
        let (Some(len), Some(kind)) = (word(at), word(at + 4)) else {
            return Err(Error::at_offset(at, "the file ends inside a GLB chunk header"));
        };
        if at + 8 + len > length {
            return Err(Error::at_offset(at, format!("GLB chunk {chunk} ({len} bytes) runs past the end of the file")));
        }
        if chunk == 0 && kind != 0x4E4F_534A {
            return Err(Error::at_offset(at + 4, "the first GLB chunk is not JSON"));
        }
        at += 8 + len;
        chunk += 1;
    }
    Ok(())
}

/// What a data URI holds, or `None` when the URI is not one.
fn data_uri(uri: &str) -> Option<Result<Vec<u8>>> {
    let rest = uri.strip_prefix("data:")?;
    let (meta, data) = rest.split_once(',')?;
    if !meta.ends_with(";base64") {
        return Some(Err(bad("a data URI that is not base64")));
    }
    Some(
        base64::engine::general_purpose::STANDARD
            .decode(data.trim())
            .map_err(|e| bad(format!("a data URI does not decode: {e}"))),
    )
}

fn mime_of(uri: &str) -> Option<String> {
    uri.strip_prefix("data:").and_then(|r| r.split([';', ',']).next()).map(str::to_string)
}

/// The last path component of a URI (`%20` and friends decoded), the name files are matched by.
fn file_name(uri: &str) -> String {
    let last = uri.rsplit(['/', '\\']).next().unwrap_or(uri);
    let bytes = last.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            if let Some(v) = last.get(i + 1..i + 3).and_then(|h| u8::from_str_radix(h, 16).ok()) {
                out.push(v);
                i += 3;
                continue;
            }
        }
        out.push(bytes[i]);
        i += 1;
    }
    String::from_utf8_lossy(&out).into_owned()
}

struct Data<'a> {
    buffers: Vec<Option<Cow<'a, [u8]>>>,
    names: Vec<String>,
}

impl Data<'_> {
    fn buffer(&self, index: usize) -> Result<&[u8]> {
        match self.buffers.get(index) {
            Some(Some(b)) => Ok(b),
            _ => Err(bad(format!(
                "buffer {index} ('{}') was not given: open it together with the .gltf",
                self.names.get(index).map_or("", |s| s.as_str())
            ))),
        }
    }
}

/// An accessor's elements as f32 (`N` components each), normalised integers scaled to 0..1 or
/// -1..1, after checking that every byte read lies inside its view and buffer.
fn read_floats<const N: usize>(a: &gltf::Accessor, data: &Data, what: &str) -> Result<Vec<[f32; N]>> {
    let dims = match a.dimensions() {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 => 4,
        d => return Err(bad(format!("accessor {} ({what}) is a {d:?}", a.index()))),
    };
    if dims < N {
        return Err(bad(format!("accessor {} ({what}) has {dims} components, {N} needed", a.index())));
    }
    let raw = bytes_of(a, dims, data, what)?;
    let (bytes, stride) = (raw.0, raw.1);
    let size = a.data_type().size();
    let normalized = a.normalized();
    let mut out = Vec::with_capacity(a.count());
    for i in 0..a.count() {
        let e = &bytes[i * stride..];
        let mut v = [0f32; N];
        for (k, c) in v.iter_mut().enumerate() {
            let b = &e[k * size..k * size + size];
            *c = match a.data_type() {
                DataType::F32 => f32::from_le_bytes([b[0], b[1], b[2], b[3]]),
                DataType::U8 if normalized => b[0] as f32 / 255.0,
                DataType::U16 if normalized => u16::from_le_bytes([b[0], b[1]]) as f32 / 65535.0,
                DataType::I8 if normalized => (b[0] as i8 as f32 / 127.0).max(-1.0),
                DataType::I16 if normalized => (i16::from_le_bytes([b[0], b[1]]) as f32 / 32767.0).max(-1.0),
                DataType::U8 => b[0] as f32,
                DataType::U16 => u16::from_le_bytes([b[0], b[1]]) as f32,
                DataType::I8 => b[0] as i8 as f32,
                DataType::I16 => i16::from_le_bytes([b[0], b[1]]) as f32,
                DataType::U32 => u32::from_le_bytes([b[0], b[1], b[2], b[3]]) as f32,
            };
            if !c.is_finite() {
                return Err(bad(format!("accessor {} ({what}) element {i} is not finite", a.index())));
            }
        }
        out.push(v);
    }
    Ok(out)
}

/// The accessor's bytes from its first element (elements `stride` apart), checked in range.
fn bytes_of<'d>(a: &gltf::Accessor, dims: usize, data: &'d Data, what: &str) -> Result<(&'d [u8], usize)> {
    if a.sparse().is_some() {
        return Err(bad(format!("accessor {} ({what}) is sparse; sparse accessors are not read", a.index())));
    }
    let Some(view) = a.view() else {
        return Err(bad(format!("accessor {} ({what}) has no buffer view", a.index())));
    };
    let element = a.data_type().size() * dims;
    let stride = view.stride().unwrap_or(element);
    if stride < element {
        return Err(bad(format!(
            "accessor {} ({what}): stride {stride} is less than its {element}-byte elements",
            a.index()
        )));
    }
    let buffer = data.buffer(view.buffer().index())?;
    let count = a.count();
    let start = view.offset().checked_add(a.offset());
    let span = if count == 0 { Some(0) } else { (count - 1).checked_mul(stride).and_then(|s| s.checked_add(element)) };
    let end = start.zip(span).and_then(|(s, n)| s.checked_add(n));
    let view_end = view.offset().checked_add(view.length());
    match (start, end, view_end) {
        (Some(s), Some(e), Some(ve)) if e <= ve && e <= buffer.len() => Ok((&buffer[s..e.max(s)], stride)),
        _ => Err(bad(format!(
            "accessor {} ({what}) reads past its buffer view or buffer ({} elements of {element} bytes, stride {stride})",
            a.index(),
            count
        ))),
    }
}

fn read_indices(a: &gltf::Accessor, data: &Data) -> Result<Vec<u32>> {
    if a.dimensions() != Dimensions::Scalar {
        return Err(bad(format!("index accessor {} is not scalar", a.index())));
    }
    let (bytes, stride) = bytes_of(a, 1, data, "indices")?;
    let size = a.data_type().size();
    (0..a.count())
        .map(|i| {
            let b = &bytes[i * stride..i * stride + size];
            match a.data_type() {
                DataType::U8 => Ok(b[0] as u32),
                DataType::U16 => Ok(u16::from_le_bytes([b[0], b[1]]) as u32),
                DataType::U32 => Ok(u32::from_le_bytes([b[0], b[1], b[2], b[3]])),
                t => Err(bad(format!("index accessor {} has component type {t:?}", a.index()))),
            }
        })
        .collect()
}

/// The document, validated. gltf-json 1.4.1's validation indexes `accessors` by a primitive's
/// `POSITION` before it checks that index, and gltf 1.4.1 unwraps an image's `mimeType` and
/// `uri`: both panicked on damaged files in our fuzzing, so those are checked here first.
fn parse(bytes: &[u8]) -> Result<gltf::Gltf> {
    let raw = gltf::Gltf::from_slice_without_validation(bytes).map_err(|e| bad(e.to_string()))?;
    let root = raw.document.into_json();
    for (m, mesh) in root.meshes.iter().enumerate() {
        for (p, prim) in mesh.primitives.iter().enumerate() {
            if let Some(i) = prim.attributes.values().map(|i| i.value()).find(|&i| i >= root.accessors.len()) {
                return Err(bad(format!(
                    "mesh {m} primitive {p} names accessor {i}, but there are {}",
                    root.accessors.len()
                )));
            }
        }
    }
    // The crate unwraps these when an image's source is asked for; validation lets them by.
    for (i, img) in root.images.iter().enumerate() {
        match (&img.buffer_view, &img.uri, &img.mime_type) {
            (Some(_), _, None) => return Err(bad(format!("image {i} has a bufferView but no mimeType"))),
            (None, None, _) => return Err(bad(format!("image {i} has neither a uri nor a bufferView"))),
            _ => {}
        }
    }
    let document = gltf::Document::from_json(root).map_err(|e| bad(e.to_string()))?;
    Ok(gltf::Gltf { document, blob: raw.blob })
}

pub fn read(
    bytes: &[u8],
    libraries: &MaterialLibraries,
    progress: &mut Progress,
) -> Result<(Mesh, Vec<String>, Vec<Image>)> {
    if bytes.starts_with(b"glTF") {
        check_glb(bytes)?;
    }
    let g = parse(bytes)?;
    let mut warnings = Vec::new();
    let blob = g.blob.as_deref();
    let mut data = Data { buffers: Vec::new(), names: Vec::new() };
    for b in g.document.buffers() {
        let (buffer, name) = match b.source() {
            gltf::buffer::Source::Bin => (blob.map(Cow::Borrowed), "GLB binary chunk".to_string()),
            gltf::buffer::Source::Uri(uri) => match data_uri(uri) {
                Some(decoded) => (Some(Cow::Owned(decoded?)), "data URI".to_string()),
                None => (libraries.get(&file_name(uri)).map(Cow::Borrowed), file_name(uri)),
            },
        };
        if buffer.as_ref().is_some_and(|d| d.len() < b.length()) {
            return Err(bad(format!(
                "buffer {} ('{name}') has {} bytes, {} declared",
                b.index(),
                buffer.map_or(0, |d| d.len()),
                b.length()
            )));
        }
        data.buffers.push(buffer);
        data.names.push(name);
    }
    progress.report(ProgressStage::Parsing, 0.1)?;

    // Images: a name for each (its file name, its own name, or a made-up one), and the bytes
    // of those inside the file.
    let mut image_names = Vec::new();
    let mut images = Vec::new();
    for img in g.document.images() {
        let (name, bytes, mime) = match img.source() {
            gltf::image::Source::View { view, mime_type } => {
                let ext =
                    if mime_type.contains("jpeg") { "jpg" } else { mime_type.rsplit('/').next().unwrap_or("png") };
                let name = img.name().map_or_else(|| format!("image{}.{ext}", img.index()), str::to_string);
                let buffer = data.buffer(view.buffer().index())?;
                let slice = view.offset().checked_add(view.length()).and_then(|e| buffer.get(view.offset()..e));
                let slice = slice.ok_or_else(|| bad(format!("image {} lies outside its buffer", img.index())))?;
                (name, Some(slice.to_vec()), Some(mime_type.to_string()))
            }
            gltf::image::Source::Uri { uri, mime_type } => match data_uri(uri) {
                Some(decoded) => {
                    let mime = mime_type.map(str::to_string).or_else(|| mime_of(uri));
                    let ext = if mime.as_deref().is_some_and(|m| m.contains("jpeg")) { "jpg" } else { "png" };
                    (
                        img.name().map_or_else(|| format!("image{}.{ext}", img.index()), str::to_string),
                        Some(decoded?),
                        mime,
                    )
                }
                None => (file_name(uri), None, mime_type.map(str::to_string)),
            },
        };
        if let Some(bytes) = bytes {
            images.push(Image { name: name.clone(), mime, bytes });
        }
        image_names.push(name);
    }

    let mut b = Builder::default();
    let mut materials: HashMap<Option<usize>, u32> = HashMap::new();
    let mut skipped_modes = 0usize;
    let mut skipped_extra_uvs = false;
    // Nodes with their world transform, depth first; a node met twice (a cycle, or shared by two
    // parents, which the spec forbids) is read once.
    let roots: Vec<gltf::Node> = match g.document.default_scene() {
        Some(s) => s.nodes().collect(),
        None if g.document.scenes().len() > 0 => {
            g.document.scenes().flat_map(|s| s.nodes().collect::<Vec<_>>()).collect()
        }
        None => g.document.nodes().collect(),
    };
    let mut seen = vec![false; g.document.nodes().len()];
    let mut stack: Vec<(gltf::Node, DMat4)> = roots.into_iter().rev().map(|n| (n, DMat4::IDENTITY)).collect();
    let meshes = g.document.meshes().len().max(1);
    let mut done = 0usize;
    while let Some((node, parent)) = stack.pop() {
        if std::mem::replace(&mut seen[node.index()], true) {
            continue;
        }
        let local = DMat4::from_cols_array_2d(&node.transform().matrix().map(|c| c.map(f64::from)));
        let world = parent * local;
        for child in node.children().collect::<Vec<_>>().into_iter().rev() {
            stack.push((child, world));
        }
        let Some(mesh) = node.mesh() else { continue };
        done += 1;
        progress.report(ProgressStage::Parsing, 0.1 + 0.9 * (done as f64 / meshes as f64).min(1.0))?;
        let name = node.name().or(mesh.name()).map_or_else(|| format!("node {}", node.index()), str::to_string);
        b.part(Some(name));
        let normal_matrix = world.inverse().transpose();
        let flip = world.determinant() < 0.0;
        for prim in mesh.primitives() {
            let what = format!("mesh {} primitive {}", mesh.index(), prim.index());
            if !matches!(prim.mode(), Mode::Triangles | Mode::TriangleStrip | Mode::TriangleFan) {
                skipped_modes += 1;
                continue;
            }
            let positions = prim.get(&Semantic::Positions).ok_or_else(|| bad(format!("{what} has no POSITION")))?;
            let positions = read_floats::<3>(&positions, &data, "POSITION")?;
            let normals = prim.get(&Semantic::Normals).map(|a| read_floats::<3>(&a, &data, "NORMAL")).transpose()?;
            let uvs =
                prim.get(&Semantic::TexCoords(0)).map(|a| read_floats::<2>(&a, &data, "TEXCOORD_0")).transpose()?;
            skipped_extra_uvs |= prim.get(&Semantic::TexCoords(1)).is_some();
            let colors = prim.get(&Semantic::Colors(0)).map(|a| read_floats::<3>(&a, &data, "COLOR_0")).transpose()?;
            for (attr, n) in [
                ("NORMAL", normals.as_ref().map(Vec::len)),
                ("TEXCOORD_0", uvs.as_ref().map(Vec::len)),
                ("COLOR_0", colors.as_ref().map(Vec::len)),
            ] {
                if n.is_some_and(|n| n != positions.len()) {
                    return Err(bad(format!(
                        "{what}: {attr} has {} elements for {} positions",
                        n.unwrap_or(0),
                        positions.len()
                    )));
                }
            }
            let material = prim.material();
            let key = material.index();
            let id = match materials.get(&key) {
                Some(&id) => id,
                None => {
                    let id = b.material(material_of(&material, &image_names));
                    materials.insert(key, id);
                    id
                }
            };
            b.use_material(id);
            let base = b.raw_vertices() as u32;
            let (uv_base, normal_base) = (b.uv_count() as u32, b.normal_count() as u32);
            for (i, p) in positions.iter().enumerate() {
                let q = world.transform_point3(Vec3::from_array(*p).as_dvec3()).as_vec3();
                if !q.is_finite() {
                    return Err(bad(format!("{what}: position {i} leaves 32-bit floats under the node transform")));
                }
                b.vertex(q, colors.as_ref().map(|c| c[i]));
            }
            for n in normals.iter().flatten() {
                b.normal(placed_normal(*n, Some(normal_matrix)));
            }
            for uv in uvs.iter().flatten() {
                b.uv(flip_v(*uv));
            }
            let indices = match prim.indices() {
                Some(a) => read_indices(&a, &data)?,
                None => (0..positions.len() as u32).collect(),
            };
            let triangles = fan_or_strip(prim.mode(), &indices);
            for t in triangles {
                let t = if flip { [t[0], t[2], t[1]] } else { t };
                let raw = t.map(|i| i.wrapping_add(base));
                if t.iter().any(|&i| i as usize >= positions.len()) {
                    return Err(bad(format!(
                        "{what}: index {} is beyond its {} vertices",
                        t.iter().max().unwrap_or(&0),
                        positions.len()
                    )));
                }
                let _ = b.triangle(
                    raw,
                    uvs.is_some().then(|| t.map(|i| i + uv_base)),
                    normals.is_some().then(|| t.map(|i| i + normal_base)),
                );
            }
        }
    }
    if skipped_modes > 0 {
        warnings.push(format!("skipped primitives that are points or lines: {skipped_modes}"));
    }
    if skipped_extra_uvs {
        warnings.push("only the first UV set (TEXCOORD_0) is kept".to_string());
    }
    let (mesh, mut w) = b.finish("glTF")?;
    warnings.append(&mut w);
    Ok((mesh, warnings, images))
}

fn fan_or_strip(mode: Mode, i: &[u32]) -> Vec<[u32; 3]> {
    match mode {
        Mode::TriangleStrip => (2..i.len())
            .map(|k| if k % 2 == 0 { [i[k - 2], i[k - 1], i[k]] } else { [i[k - 1], i[k - 2], i[k]] })
            .collect(),
        Mode::TriangleFan => (2..i.len()).map(|k| [i[0], i[k - 1], i[k]]).collect(),
        _ => i.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect(),
    }
}

/// glTF's UV origin is the image's top left, OBJ's (and the core's, and three.js's with its
/// default `flipY`) the bottom left: v becomes 1 − v both ways.
fn flip_v([u, v]: [f32; 2]) -> [f32; 2] {
    [u, 1.0 - v]
}

fn material_of(m: &gltf::Material, image_names: &[String]) -> Material {
    if m.index().is_none() {
        return Material::default();
    }
    let pbr = m.pbr_metallic_roughness();
    let [r, g, b, _] = pbr.base_color_factor();
    let name_of = |t: gltf::Texture| image_names.get(t.source().index()).cloned();
    Material {
        name: Some(m.name().map_or_else(|| format!("material{}", m.index().unwrap_or(0)), str::to_string)),
        color: Some([r, g, b]),
        maps: TextureMaps {
            diffuse: pbr.base_color_texture().and_then(|t| name_of(t.texture())),
            normal: m.normal_texture().and_then(|t| name_of(t.texture())),
            emissive: m.emissive_texture().and_then(|t| name_of(t.texture())),
            ..TextureMaps::default()
        },
    }
}

/// A GLB of the mesh: positions as placed under `transform` (or the file's), the file's normals
/// and UVs, vertex colours, materials with their colour, and their base colour image when
/// `images` holds bytes under the material's map name.
pub fn write_glb(mesh: &Mesh, name: &str, transform: Option<DMat4>, images: &[Image]) -> Vec<u8> {
    let p = placed_positions(mesh, transform);
    let flip = mirrors(transform);
    let inverse_transpose = transform.map(|m| m.inverse().transpose());
    let uvs = mesh.uvs();
    let normals = mesh.file_normals();
    let colors = mesh.vertex_colors();
    // One glTF vertex per distinct (position, UV, normal) of the corners.
    let split = super::split::Split::of(mesh);
    let vertices: Vec<(u32, u32, u32)> = (0..split.vertex.len())
        .map(|d| {
            let of = |l: &Option<Vec<u32>>| l.as_ref().map_or(0, |l| l[d]);
            (split.vertex[d], of(&split.uv), of(&split.normal))
        })
        .collect();
    let corner_vertex = split.corners;
    let mut bin: Vec<u8> = Vec::new();
    let mut views = Vec::new();
    let mut accessors = Vec::new();
    let mut push_view = |bin: &mut Vec<u8>, bytes: &[u8], target: Option<u32>| {
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
        }
        let mut v = serde_json::json!({ "buffer": 0, "byteOffset": bin.len(), "byteLength": bytes.len() });
        if let Some(t) = target {
            v["target"] = t.into();
        }
        bin.extend_from_slice(bytes);
        views.push(v);
        views.len() - 1
    };
    let floats = |values: &mut dyn Iterator<Item = f32>| values.flat_map(f32::to_le_bytes).collect::<Vec<u8>>();
    let mut lo = [f32::INFINITY; 3];
    let mut hi = [f32::NEG_INFINITY; 3];
    for &(v, _, _) in &vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(p[v as usize][k]);
            hi[k] = hi[k].max(p[v as usize][k]);
        }
    }
    let pos = floats(&mut vertices.iter().flat_map(|&(v, _, _)| p[v as usize].to_array()));
    let view = push_view(&mut bin, &pos, Some(34962));
    accessors.push(serde_json::json!({ "bufferView": view, "componentType": 5126, "count": vertices.len(), "type": "VEC3", "min": lo, "max": hi }));
    let mut attributes = serde_json::json!({ "POSITION": 0 });
    if let Some(n) = normals {
        let bytes =
            floats(&mut vertices.iter().flat_map(|&(_, _, i)| placed_normal(n.values[i as usize], inverse_transpose)));
        let view = push_view(&mut bin, &bytes, Some(34962));
        accessors.push(
            serde_json::json!({ "bufferView": view, "componentType": 5126, "count": vertices.len(), "type": "VEC3" }),
        );
        attributes["NORMAL"] = (accessors.len() - 1).into();
    }
    if let Some(u) = uvs {
        let bytes = floats(&mut vertices.iter().flat_map(|&(_, i, _)| flip_v(u.values[i as usize])));
        let view = push_view(&mut bin, &bytes, Some(34962));
        accessors.push(
            serde_json::json!({ "bufferView": view, "componentType": 5126, "count": vertices.len(), "type": "VEC2" }),
        );
        attributes["TEXCOORD_0"] = (accessors.len() - 1).into();
    }
    if let Some(c) = colors {
        let bytes = floats(&mut vertices.iter().flat_map(|&(v, _, _)| c[v as usize]));
        let view = push_view(&mut bin, &bytes, Some(34962));
        accessors.push(
            serde_json::json!({ "bufferView": view, "componentType": 5126, "count": vertices.len(), "type": "VEC3" }),
        );
        attributes["COLOR_0"] = (accessors.len() - 1).into();
    }
    // Materials and their images (each image embedded once, however many maps use it).
    let mut gl_images: Vec<serde_json::Value> = Vec::new();
    let mut image_names: Vec<&str> = Vec::new();
    let mut texture_of = |bin: &mut Vec<u8>, map: Option<&str>| -> Option<usize> {
        let img = images.iter().find(|im| Some(im.name.as_str()) == map)?;
        if let Some(k) = image_names.iter().position(|&n| n == img.name) {
            return Some(k);
        }
        let view = push_view(bin, &img.bytes, None);
        let mime = img.mime.clone().unwrap_or_else(|| super::mime_of_name(&img.name).to_string());
        gl_images.push(serde_json::json!({ "bufferView": view, "mimeType": mime, "name": img.name }));
        image_names.push(&img.name);
        Some(gl_images.len() - 1)
    };
    let materials: Vec<serde_json::Value> = mesh
        .materials()
        .iter()
        .enumerate()
        .map(|(i, m)| {
            let c = m.color.unwrap_or([1.0; 3]);
            let mut pbr = serde_json::json!({ "baseColorFactor": [c[0], c[1], c[2], 1.0], "metallicFactor": 0.0 });
            let name = m.name.clone().unwrap_or_else(|| format!("material{i}"));
            let mut out = serde_json::json!({ "name": name });
            if let Some(k) = texture_of(&mut bin, m.maps.diffuse.as_deref()) {
                pbr["baseColorTexture"] = serde_json::json!({ "index": k });
            }
            if let Some(k) = texture_of(&mut bin, m.maps.normal.as_deref()) {
                out["normalTexture"] = serde_json::json!({ "index": k });
            }
            if let Some(k) = texture_of(&mut bin, m.maps.emissive.as_deref()) {
                out["emissiveTexture"] = serde_json::json!({ "index": k });
                out["emissiveFactor"] = serde_json::json!([1.0, 1.0, 1.0]);
            }
            out["pbrMetallicRoughness"] = pbr;
            out
        })
        .collect();
    // One texture per image, same index.
    let textures: Vec<serde_json::Value> = (0..gl_images.len()).map(|k| serde_json::json!({ "source": k })).collect();
    // A primitive per run of one material, in triangle order.
    let mut primitives = Vec::new();
    let tm = mesh.triangle_materials();
    let mut start = 0;
    while start < tm.len() {
        let end = (start..tm.len()).find(|&t| tm[t] != tm[start]).unwrap_or(tm.len());
        let mut idx = Vec::with_capacity((end - start) * 12);
        for t in start..end {
            let c = &corner_vertex[t * 3..t * 3 + 3];
            let order = if flip { [c[0], c[2], c[1]] } else { [c[0], c[1], c[2]] };
            for v in order {
                idx.extend_from_slice(&v.to_le_bytes());
            }
        }
        let view = push_view(&mut bin, &idx, Some(34963));
        accessors.push(serde_json::json!({ "bufferView": view, "componentType": 5125, "count": (end - start) * 3, "type": "SCALAR" }));
        primitives.push(serde_json::json!({ "attributes": attributes, "indices": accessors.len() - 1, "material": tm[start], "mode": 4 }));
        start = end;
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let mut doc = serde_json::json!({
        "asset": { "version": "2.0", "generator": "Meshscope" },
        "scene": 0,
        "scenes": [{ "nodes": [0] }],
        "nodes": [{ "mesh": 0, "name": name }],
        "meshes": [{ "name": name, "primitives": primitives }],
        "materials": materials,
        "accessors": accessors,
        "bufferViews": views,
        "buffers": [{ "byteLength": bin.len() }],
    });
    if !gl_images.is_empty() {
        doc["images"] = gl_images.into();
        doc["textures"] = textures.into();
    }
    let mut json = serde_json::to_vec(&doc).unwrap_or_default();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(total as u32).to_le_bytes());
    out.extend_from_slice(&(json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::CornerAttribute;
    use crate::testing::cube;

    fn load(bytes: &[u8]) -> Result<(Mesh, Vec<String>, Vec<Image>)> {
        read(bytes, &MaterialLibraries::default(), &mut Progress::none())
    }

    fn textured_cube() -> Mesh {
        let m = cube(1.0, Vec3::ZERO);
        let uv = CornerAttribute::new(
            vec![[0.0, 0.0], [1.0, 0.0], [0.0, 1.0]],
            (0..12).map(|t| [0, 1 + t % 2, 2]).collect(),
        );
        let n = CornerAttribute::new(vec![[0.0, 0.0, 1.0], [1.0, 0.0, 0.0]], (0..12).map(|t| [t % 2; 3]).collect());
        let mat = Material {
            name: Some("skin".into()),
            color: Some([1.0, 0.5, 0.25]),
            maps: TextureMaps { diffuse: Some("skin.png".into()), ..TextureMaps::default() },
        };
        m.with_uvs(uv).unwrap().with_normals(n).unwrap().with_materials(vec![0; 12], vec![mat]).unwrap()
    }

    #[test]
    fn glb_round_trip_keeps_counts_attributes_and_the_texture() {
        let m = textured_cube();
        let png = Image { name: "skin.png".into(), mime: Some("image/png".into()), bytes: b"\x89PNG fake".to_vec() };
        let glb = write_glb(&m, "cube", None, std::slice::from_ref(&png));
        let (back, w, images) = load(&glb).unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(back.triangles().len(), 12);
        assert_eq!(back.positions().len(), 8, "welded back to the 8 corners");
        assert_eq!(
            (0..12).map(|t| back.corners(t)).collect::<Vec<_>>(),
            (0..12).map(|t| m.corners(t)).collect::<Vec<_>>()
        );
        for t in 0..12 {
            assert_eq!(back.uvs().unwrap().triangle(t), m.uvs().unwrap().triangle(t));
            assert_eq!(back.file_normals().unwrap().triangle(t), m.file_normals().unwrap().triangle(t));
        }
        assert_eq!(back.materials()[0].name.as_deref(), Some("skin"));
        assert_eq!(back.materials()[0].color, Some([1.0, 0.5, 0.25]));
        assert_eq!(back.materials()[0].maps.diffuse.as_deref(), Some("skin.png"));
        assert_eq!(images, vec![png]);
    }

    #[test]
    fn node_transforms_apply_and_mirrors_keep_the_outside() {
        let m = cube(1.0, Vec3::ZERO);
        let mirror = DMat4::from_scale(glam::DVec3::new(-2.0, 2.0, 2.0));
        let (back, _, _) = load(&write_glb(&m, "c", Some(mirror), &[])).unwrap();
        let v = crate::MeshStats::of(&back).volume.unwrap();
        assert!((v - 8.0).abs() < 1e-9, "{v}");
        // The same as a node transform: the file's mesh untouched, the node mirroring it.
        let glb = write_glb(&m, "c", None, &[]);
        let json_len = u32::from_le_bytes(glb[12..16].try_into().unwrap()) as usize;
        let json = std::str::from_utf8(&glb[20..20 + json_len]).unwrap().trim_end();
        let json = json.replacen("\"mesh\":0", "\"mesh\":0,\"scale\":[-2,2,2]", 1);
        let gltf_text = json.replacen(
            "\"buffers\":[{",
            &format!(
                "\"buffers\":[{{\"uri\":\"data:application/octet-stream;base64,{}\",",
                base64::engine::general_purpose::STANDARD.encode(&glb[28 + json_len..])
            ),
            1,
        );
        let (back, w, _) = load(gltf_text.as_bytes()).unwrap();
        assert!(w.is_empty(), "{w:?}");
        let v = crate::MeshStats::of(&back).volume.unwrap();
        assert!((v - 8.0).abs() < 1e-9, "{v}");
    }

    #[test]
    fn bad_files_say_what_and_where() {
        let glb = write_glb(&cube(1.0, Vec3::ZERO), "c", None, &[]);
        let e = load(&glb[..glb.len() - 9]).unwrap_err();
        assert!(e.offset().is_some(), "{e}");
        let mut v1 = glb.clone();
        v1[4] = 1;
        assert_eq!(load(&v1).unwrap_err().offset(), Some(4));
        let e = load(br#"{"asset":{"version":"2.0"},"buffers":[{"uri":"missing.bin","byteLength":4}],"bufferViews":[{"buffer":0,"byteLength":4}],"accessors":[{"bufferView":0,"componentType":5126,"count":1,"type":"VEC3","min":[0,0,0],"max":[0,0,0]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}]}"#).unwrap_err();
        assert!(e.to_string().contains("'missing.bin') was not given"), "{e}");
        let mut libs = MaterialLibraries::default();
        libs.insert("missing.bin", vec![0; 4]);
        let e = read(br#"{"asset":{"version":"2.0"},"buffers":[{"uri":"missing.bin","byteLength":4}],"bufferViews":[{"buffer":0,"byteLength":4}],"accessors":[{"bufferView":0,"componentType":5126,"count":1,"type":"VEC3","min":[0,0,0],"max":[0,0,0]}],"meshes":[{"primitives":[{"attributes":{"POSITION":0}}]}],"nodes":[{"mesh":0}]}"#, &libs, &mut Progress::none()).unwrap_err();
        assert!(e.to_string().contains("reads past"), "{e}");
        assert!(load(b"{not json").is_err());
    }

    /// Regression: found by formats_fuzz; both panicked inside the gltf crate.
    #[test]
    fn dangling_position_accessor_and_image_without_mime_type_are_errors() {
        let e = load(br#"{"asset":{"version":"2.0"},"meshes":[{"primitives":[{"attributes":{"POSITION":3}}]}]}"#)
            .unwrap_err();
        assert!(e.to_string().contains("names accessor 3, but there are 0"), "{e}");
        let e = load(br#"{"asset":{"version":"2.0"},"buffers":[{"byteLength":4,"uri":"data:application/octet-stream;base64,AAAAAA=="}],"bufferViews":[{"buffer":0,"byteLength":4}],"images":[{"bufferView":0}]}"#).unwrap_err();
        assert!(e.to_string().contains("image 0 has a bufferView but no mimeType"), "{e}");
        let e = load(br#"{"asset":{"version":"2.0"},"images":[{}]}"#).unwrap_err();
        assert!(e.to_string().contains("neither a uri nor a bufferView"), "{e}");
    }

    #[test]
    fn strips_and_fans_follow_the_spec() {
        assert_eq!(fan_or_strip(Mode::TriangleStrip, &[0, 1, 2, 3]), vec![[0, 1, 2], [2, 1, 3]]);
        assert_eq!(fan_or_strip(Mode::TriangleFan, &[0, 1, 2, 3]), vec![[0, 1, 2], [0, 2, 3]]);
        assert_eq!(file_name("dir/my%20tex.png"), "my tex.png");
    }
}
