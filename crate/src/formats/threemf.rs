//! 3MF (3D Manufacturing Format): a zip ([`super::zip`]) whose model part (named by the
//! package relationships, usually `3D/3dmodel.model`) is XML: `<object>`s holding a `<mesh>`
//! (`<vertex x y z/>`, `<triangle v1 v2 v3/>`) or `<components>` (other objects under a
//! transform), and a `<build>` of items (objects placed by a transform). Every build item's
//! meshes are read under the composed transforms, one part per placed mesh; `basematerials`
//! colours become materials. XML errors name the part and its line.

use super::builder::Builder;
use super::zip;
use crate::error::{Error, Result};
use crate::mesh::{Material, Mesh};
use crate::progress::{Progress, ProgressStage};
use ahash::AHashMap as HashMap;
use glam::{DMat4, DVec4, Vec3};
use quick_xml::events::{BytesStart, Event};

/// The largest model part inflated (the worker's file limit is far below it).
const MAX_PART: usize = 1 << 31;

/// Corners and the (basematerials id, index) of a triangle, when it has one.
type Triangle = ([u32; 3], Option<(u32, u32)>);

#[derive(Default)]
struct Object {
    name: Option<String>,
    positions: Vec<Vec3>,
    triangles: Vec<Triangle>,
    components: Vec<(u32, DMat4)>,
    line: usize,
}

pub fn read(bytes: &[u8], progress: &mut Progress) -> Result<(Mesh, Vec<String>)> {
    let entries = zip::entries(bytes)?;
    let find = |name: &str| {
        entries.iter().find(|e| e.name.trim_start_matches('/').eq_ignore_ascii_case(name.trim_start_matches('/')))
    };
    // The start part is what the package relationships name; the usual path otherwise.
    let mut model_name = "3D/3dmodel.model".to_string();
    if let Some(rels) = find("_rels/.rels") {
        let rels = zip::read(bytes, rels, 1 << 20)?;
        if let Some(target) = start_part(&String::from_utf8_lossy(&rels)) {
            model_name = target;
        }
    }
    let entry = find(&model_name)
        .or_else(|| entries.iter().find(|e| e.name.to_ascii_lowercase().ends_with(".model")))
        .ok_or_else(|| Error::Format {
            format: "3MF",
            message: format!("the package has no model part ('{model_name}')"),
        })?;
    progress.report(ProgressStage::Inflating, 0.0)?;
    let xml = zip::read(bytes, entry, MAX_PART)?;
    let xml = String::from_utf8(xml).map_err(|e| Error::Format {
        format: "3MF",
        message: format!("{} is not UTF-8 text (at byte {})", entry.name, e.utf8_error().valid_up_to()),
    })?;
    parse_model(&xml, &entry.name, progress)
}

/// The `Target` of the relationship whose type ends in `/3dmodel`.
fn start_part(rels: &str) -> Option<String> {
    let mut r = quick_xml::Reader::from_str(rels);
    loop {
        match r.read_event() {
            Ok(Event::Start(e) | Event::Empty(e)) if e.local_name().as_ref() == b"Relationship" => {
                let ty = attr(&e, b"Type").unwrap_or_default();
                if ty.ends_with("/3dmodel") {
                    return attr(&e, b"Target");
                }
            }
            Ok(Event::Eof) | Err(_) => return None,
            _ => {}
        }
    }
}

fn attr(e: &BytesStart, key: &[u8]) -> Option<String> {
    e.attributes()
        .flatten()
        .find(|a| a.key.local_name().as_ref() == key)
        .and_then(|a| a.unescape_value().ok().map(|v| v.into_owned()))
}

/// Line of byte `at` of `text`.
fn line_of(text: &str, at: usize) -> usize {
    1 + text.as_bytes()[..at.min(text.len())].iter().filter(|&&b| b == b'\n').count()
}

/// Line numbers of increasing offsets, counted once (objects and items are many in a build plate).
struct Lines<'a> {
    text: &'a [u8],
    at: usize,
    line: usize,
}

impl Lines<'_> {
    fn at(&mut self, at: usize) -> usize {
        let at = at.min(self.text.len());
        if at >= self.at {
            self.line += self.text[self.at..at].iter().filter(|&&b| b == b'\n').count();
            self.at = at;
        }
        self.line
    }
}

fn parse_model(xml: &str, part: &str, progress: &mut Progress) -> Result<(Mesh, Vec<String>)> {
    let err = |at: usize, message: String| Error::Format {
        format: "3MF",
        message: format!("{part} line {}: {message}", line_of(xml, at)),
    };
    let mut r = quick_xml::Reader::from_str(xml);
    let mut objects: HashMap<u32, Object> = HashMap::new();
    let mut order: Vec<u32> = Vec::new();
    let mut current: Option<(u32, Object)> = None;
    let mut base_groups: HashMap<u32, Vec<Material>> = HashMap::new();
    let mut base: Option<(u32, Vec<Material>)> = None;
    let mut build: Vec<(u32, DMat4, usize)> = Vec::new();
    let mut default_material: Option<(u32, u32)> = None;
    let mut next_report = 0usize;
    let mut lines = Lines { text: xml.as_bytes(), at: 0, line: 1 };
    loop {
        let at = r.buffer_position() as usize;
        if at >= next_report {
            progress.report(ProgressStage::Parsing, at as f64 / xml.len().max(1) as f64)?;
            next_report = at + (1 << 20);
        }
        let event = r.read_event().map_err(|e| err(r.error_position() as usize, format!("XML: {e}")))?;
        let (e, empty) = match &event {
            Event::Start(e) => (e, false),
            Event::Empty(e) => (e, true),
            Event::End(e) => {
                match e.local_name().as_ref() {
                    b"object" => {
                        if let Some((id, o)) = current.take() {
                            order.push(id);
                            objects.insert(id, o);
                        }
                    }
                    b"basematerials" => {
                        if let Some((id, m)) = base.take() {
                            base_groups.insert(id, m);
                        }
                    }
                    _ => {}
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let number = |key: &[u8]| -> Result<Option<f64>> {
            match attr(e, key) {
                None => Ok(None),
                Some(v) => v.trim().parse::<f64>().ok().filter(|x| x.is_finite()).map(Some).ok_or_else(|| {
                    err(
                        at,
                        format!(
                            "attribute {}='{}' is not a finite number",
                            String::from_utf8_lossy(key),
                            v.chars().take(32).collect::<String>()
                        ),
                    )
                }),
            }
        };
        let index = |key: &[u8]| -> Result<Option<u32>> {
            match number(key)? {
                None => Ok(None),
                Some(v) if v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64 => Ok(Some(v as u32)),
                Some(v) => Err(err(at, format!("attribute {}={v} is not an index", String::from_utf8_lossy(key)))),
            }
        };
        match e.local_name().as_ref() {
            b"object" => {
                let id = index(b"id")?.ok_or_else(|| err(at, "object without an id".into()))?;
                default_material = index(b"pid")?.zip(index(b"pindex")?.or(Some(0)));
                let o = Object { name: attr(e, b"name"), line: lines.at(at), ..Object::default() };
                if empty {
                    order.push(id);
                    objects.insert(id, o);
                } else {
                    current = Some((id, o));
                }
            }
            b"vertex" => {
                let Some((_, o)) = current.as_mut() else { return Err(err(at, "vertex outside an object".into())) };
                let mut p = [0f32; 3];
                for (k, key) in [b"x", b"y", b"z"].iter().enumerate() {
                    let v = number(*key)?.ok_or_else(|| err(at, format!("vertex without '{}'", ["x", "y", "z"][k])))?;
                    p[k] = v as f32;
                    if !p[k].is_finite() {
                        return Err(err(at, format!("vertex coordinate {v} overflows 32-bit floats")));
                    }
                }
                o.positions.push(Vec3::from_array(p));
            }
            b"triangle" => {
                let Some((_, o)) = current.as_mut() else { return Err(err(at, "triangle outside an object".into())) };
                let mut t = [0u32; 3];
                for (k, key) in [&b"v1"[..], b"v2", b"v3"].iter().enumerate() {
                    t[k] = index(key)?.ok_or_else(|| err(at, "triangle needs v1, v2 and v3".into()))?;
                    if t[k] as usize >= o.positions.len() {
                        return Err(err(
                            at,
                            format!("triangle refers to vertex {}, but the object has {}", t[k], o.positions.len()),
                        ));
                    }
                }
                let material = match (index(b"pid")?, index(b"p1")?) {
                    (Some(pid), p) => Some((pid, p.unwrap_or(0))),
                    (None, Some(p)) => default_material.map(|(pid, _)| (pid, p)),
                    (None, None) => default_material,
                };
                o.triangles.push((t, material));
            }
            b"component" => {
                let Some((_, o)) = current.as_mut() else { return Err(err(at, "component outside an object".into())) };
                let id = index(b"objectid")?.ok_or_else(|| err(at, "component without an objectid".into()))?;
                o.components.push((id, transform(e).map_err(|m| err(at, m))?));
            }
            b"item" => {
                let id = index(b"objectid")?.ok_or_else(|| err(at, "build item without an objectid".into()))?;
                build.push((id, transform(e).map_err(|m| err(at, m))?, lines.at(at)));
            }
            b"basematerials" => base = Some((index(b"id")?.unwrap_or(0), Vec::new())),
            b"base" => {
                if let Some((_, list)) = base.as_mut() {
                    let color = attr(e, b"displaycolor").and_then(|c| hex_color(&c));
                    list.push(Material { name: attr(e, b"name"), color, ..Material::default() });
                }
            }
            _ => {}
        }
    }
    progress.report(ProgressStage::Parsing, 1.0)?;
    let mut warnings = Vec::new();
    if build.is_empty() {
        warnings.push("the 3MF has no build items: every mesh object is read once, untransformed".into());
        build = order
            .iter()
            .filter(|id| objects.get(id).is_some_and(|o| o.components.is_empty()))
            .map(|&id| (id, DMat4::IDENTITY, 0))
            .collect();
    }
    let total: usize = objects.values().map(|o| o.triangles.len()).sum();
    let mut b = Builder::with_capacity(total, total);
    let mut materials: HashMap<(u32, u32), u32> = HashMap::new();
    for (id, m, line) in build {
        place(&objects, id, m, 0, &mut b, &base_groups, &mut materials, &mut warnings, &|m| err_line(part, line, m))?;
    }
    let (mesh, mut w) = b.finish("3MF")?;
    warnings.append(&mut w);
    Ok((mesh, warnings))
}

fn err_line(part: &str, line: usize, message: String) -> Error {
    Error::Format { format: "3MF", message: format!("{part} line {line}: {message}") }
}

/// Adds object `id` under `m`, its components recursively (a component chain deeper than 32
/// is taken for a cycle).
#[allow(clippy::too_many_arguments)]
fn place(
    objects: &HashMap<u32, Object>,
    id: u32,
    m: DMat4,
    depth: usize,
    b: &mut Builder,
    groups: &HashMap<u32, Vec<Material>>,
    materials: &mut HashMap<(u32, u32), u32>,
    warnings: &mut Vec<String>,
    err: &dyn Fn(String) -> Error,
) -> Result<()> {
    let o = objects.get(&id).ok_or_else(|| err(format!("refers to object {id}, which is not defined")))?;
    if depth > 32 {
        return Err(err(format!("components nest deeper than 32 levels at object {id} (a cycle?)")));
    }
    for &(child, cm) in &o.components {
        place(objects, child, m * cm, depth + 1, b, groups, materials, warnings, err)?;
    }
    if o.triangles.is_empty() {
        return Ok(());
    }
    b.part(Some(o.name.clone().unwrap_or_else(|| format!("object {id}"))));
    let base = b.raw_vertices() as u32;
    for p in &o.positions {
        let q = m.transform_point3(p.as_dvec3()).as_vec3();
        if !q.is_finite() {
            return Err(err(format!("object {id} (line {}) leaves 32-bit floats under its transform", o.line)));
        }
        b.vertex(q, None);
    }
    let flip = m.determinant() < 0.0;
    let mut missing = false;
    for &(t, material) in &o.triangles {
        let mat = match material {
            None => 0,
            Some(key) => match materials.get(&key) {
                Some(&id) => id,
                None => {
                    let def = groups.get(&key.0).and_then(|g| g.get(key.1 as usize)).cloned();
                    missing |= def.is_none();
                    let id = b.material(def.unwrap_or_default());
                    materials.insert(key, id);
                    id
                }
            },
        };
        let mat = match material {
            Some(_) => mat,
            None => match materials.get(&(u32::MAX, 0)) {
                Some(&id) => id,
                None => {
                    let id = b.material(Material::default());
                    materials.insert((u32::MAX, 0), id);
                    id
                }
            },
        };
        b.use_material(mat);
        let t = t.map(|v| v + base);
        let t = if flip { [t[0], t[2], t[1]] } else { t };
        let _ = b.triangle(t, None, None);
    }
    if missing {
        warnings.push(format!("object {id} uses material properties that are not basematerials; shown uncoloured"));
    }
    Ok(())
}

/// `#RRGGBB` or `#RRGGBBAA` → linear-ish 0..1 RGB (as the file's sRGB values, like MTL `Kd`).
fn hex_color(s: &str) -> Option<[f32; 3]> {
    let h = s.trim().strip_prefix('#')?;
    if h.len() != 6 && h.len() != 8 {
        return None;
    }
    let c = |k: usize| u8::from_str_radix(h.get(k..k + 2)?, 16).ok().map(|v| v as f32 / 255.0);
    Some([c(0)?, c(2)?, c(4)?])
}

/// A `transform` attribute (12 numbers, row-vector convention: p' = p · M) as a column matrix.
fn transform(e: &BytesStart) -> std::result::Result<DMat4, String> {
    let Some(t) = attr(e, b"transform") else { return Ok(DMat4::IDENTITY) };
    let v: Vec<f64> = t
        .split_whitespace()
        .map(|x| x.parse::<f64>().map_err(|_| format!("transform value '{x}' is not a number")))
        .collect::<std::result::Result<_, _>>()?;
    if v.len() != 12 || v.iter().any(|x| !x.is_finite()) {
        return Err(format!("a transform needs 12 finite numbers, found '{}'", t.chars().take(64).collect::<String>()));
    }
    Ok(DMat4::from_cols(
        DVec4::new(v[0], v[1], v[2], 0.0),
        DVec4::new(v[3], v[4], v[5], 0.0),
        DVec4::new(v[6], v[7], v[8], 0.0),
        DVec4::new(v[9], v[10], v[11], 1.0),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    const RELS: &str = r#"<?xml version="1.0"?><Relationships xmlns="http://schemas.openxmlformats.org/package/2006/relationships"><Relationship Target="/3D/model.model" Id="r0" Type="http://schemas.microsoft.com/3dmanufacturing/2013/01/3dmodel"/></Relationships>"#;

    fn model(body: &str) -> String {
        format!(
            r##"<?xml version="1.0" encoding="UTF-8"?>
<model unit="millimeter" xmlns="http://schemas.microsoft.com/3dmanufacturing/core/2015/02">
 <resources>
  <basematerials id="5"><base name="red" displaycolor="#FF0000"/><base name="blue" displaycolor="#0000FFFF"/></basematerials>
  <object id="1" type="model" name="tet" pid="5" pindex="1">
   <mesh>
    <vertices><vertex x="0" y="0" z="0"/><vertex x="1" y="0" z="0"/><vertex x="0" y="1" z="0"/><vertex x="0" y="0" z="1"/></vertices>
    <triangles><triangle v1="0" v2="2" v3="1"/><triangle v1="0" v2="1" v3="3" p1="0"/><triangle v1="1" v2="2" v3="3"/><triangle v1="0" v2="3" v3="2"/></triangles>
   </mesh>
  </object>
  <object id="2" type="model"><components><component objectid="1" transform="1 0 0 0 1 0 0 0 1 10 0 0"/></components></object>
 </resources>
{body}
</model>"##
        )
    }

    fn pack(model: &str) -> Vec<u8> {
        zip::write(&[("_rels/.rels", RELS.as_bytes()), ("3D/model.model", model.as_bytes())], true)
    }

    #[test]
    fn build_items_place_objects_and_components() {
        let m = model(r#"<build><item objectid="1"/><item objectid="2" transform="2 0 0 0 2 0 0 0 2 0 0 5"/></build>"#);
        let (mesh, w) = read(&pack(&m), &mut Progress::none()).unwrap();
        assert!(w.is_empty(), "{w:?}");
        assert_eq!(mesh.triangles().len(), 8);
        assert_eq!(mesh.parts().len(), 2);
        let b = mesh.bbox();
        // Component: +10 in x; then the item: scale 2, +5 in z.
        assert_eq!((b.max.x, b.min.z, b.max.z), (22.0, 0.0, 7.0));
        let names: Vec<_> = mesh.materials().iter().map(|m| m.name.clone()).collect();
        assert_eq!(names, vec![Some("blue".into()), Some("red".into())]);
        assert_eq!(mesh.materials()[1].color, Some([1.0, 0.0, 0.0]));
        assert_eq!(&mesh.triangle_materials()[..4], &[0, 1, 0, 0]);
        let v = crate::MeshStats::of(&mesh).volume.unwrap();
        assert!((v - (1.0 + 8.0) / 6.0).abs() < 1e-9, "{v}");
    }

    #[test]
    fn bad_models_name_their_line() {
        let bad = model(r#"<build><item objectid="1"/></build>"#).replace(r#"v3="3" p1="0""#, r#"v3="9""#);
        let e = read(&pack(&bad), &mut Progress::none()).unwrap_err();
        assert!(e.to_string().contains("3D/model.model line 8: triangle refers to vertex 9"), "{e}");
        let e = read(&pack(&model(r#"<build><item objectid="7"/></build>"#)), &mut Progress::none()).unwrap_err();
        assert!(e.to_string().contains("object 7, which is not defined"), "{e}");
        let e = read(
            &pack(&model("<build><item objectid=\"1\"/></build>").replace("<vertex x=\"1\"", "<vertex x=\"nan\"")),
            &mut Progress::none(),
        );
        let e = e.unwrap_err().to_string();
        assert!(e.contains("line 7: attribute x='nan' is not a finite number"), "{e}");
        let e = read(&pack("<model><resources><object id=\"1\"><mesh></mash></object>"), &mut Progress::none())
            .unwrap_err();
        assert!(e.to_string().contains("XML"), "{e}");
        let e = read(&zip::write(&[("a.txt", b"x")], false), &mut Progress::none()).unwrap_err();
        assert!(e.to_string().contains("no model part"), "{e}");
    }

    #[test]
    fn transforms_read_as_row_vectors() {
        let e = BytesStart::from_content(r#"item transform="0 1 0 -1 0 0 0 0 1 1 2 3""#, 4);
        let m = transform(&e).unwrap();
        assert_eq!(m.transform_point3(glam::DVec3::X), glam::DVec3::new(1.0, 3.0, 3.0));
        let e = BytesStart::from_content(r#"item transform="1 0 0""#, 4);
        assert!(transform(&e).unwrap_err().contains("12 finite numbers"));
        assert_eq!(hex_color("#00FF0080"), Some([0.0, 1.0, 0.0]));
        assert_eq!(hex_color("red"), None);
    }
}
