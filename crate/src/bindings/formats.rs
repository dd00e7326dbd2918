//! JS binding for files out and the arrays a textured mesh is drawn from: type conversion only.
//! Files and images leave as `Uint8Array`s with their names; draw arrays as typed arrays.

use super::{Arg, JsResult, Workspace};
use crate::formats::split::DrawArrays;
use crate::schema::ExportOptions;
use js_sys::{Array, Float32Array, Float64Array, Object, Reflect, Uint32Array, Uint8Array};
use wasm_bindgen::prelude::*;

#[wasm_bindgen(typescript_custom_section)]
const TS: &'static str = r#"
/** One file `Workspace.exportFiles` wrote: the model file first, then (OBJ) its MTL and images. */
export interface ExportedFile {
    name: string;
    bytes: Uint8Array;
}
/** A texture image an entry's materials name, by the name its material gives it. */
export interface TextureImage {
    name: string;
    mime: string;
    bytes: Uint8Array;
}
/** `Workspace.drawArrays`: the mesh over vertices split where corners differ in UV or normal.
 * Drawn triangle t is core triangle t; `vertexMap[d]` is the core vertex of drawn vertex d
 * (absent when nothing was split: then they are the same). */
export interface DrawArrays {
    positions: Float32Array;
    normals: Float32Array;
    uvs?: Float32Array;
    colors?: Float32Array;
    indices: Uint32Array;
    vertexMap?: Uint32Array;
    /** (first index, index count, material) per run of triangles of one material. */
    groups: Uint32Array;
    /** min xyz, max xyz, centre xyz, radius: what three.js's computeBoundingBox and
     * computeBoundingSphere give over `positions`, bit for bit. */
    bounds: Float64Array;
}
"#;

pub(super) fn set(target: &Object, key: &str, value: &JsValue) -> crate::Result<()> {
    Reflect::set(target, &key.into(), value)
        .map(|_| ())
        .map_err(|_| crate::Error::Internal(format!("could not set '{key}'")))
}

#[wasm_bindgen(js_class = Workspace)]
impl Workspace {
    /// The files that make up entry `id` in `options.format` (obj, stl, ply, glb), as placed
    /// or in file coordinates: the model file first, then (OBJ) its MTL and texture images.
    #[wasm_bindgen(js_name = exportFiles, unchecked_return_type = "ExportedFile[]")]
    pub fn export_files(&self, id: u32, options: Arg<ExportOptions>) -> JsResult<JsValue> {
        let files = self.inner.export(id, &options.get()?)?;
        let out = Array::new();
        for f in files {
            let o = Object::new();
            set(&o, "name", &f.name.into())?;
            set(&o, "bytes", &Uint8Array::from(f.bytes.as_slice()))?;
            out.push(&o);
        }
        Ok(out.into())
    }

    /// The texture images entry `id`'s materials name that the core has, each once.
    #[wasm_bindgen(unchecked_return_type = "TextureImage[]")]
    pub fn textures(&self, id: u32) -> JsResult<JsValue> {
        let out = Array::new();
        for img in self.inner.textures(id)? {
            let o = Object::new();
            let mime = img.mime.clone().unwrap_or_else(|| crate::formats::mime_of_name(&img.name).to_string());
            set(&o, "name", &img.name.into())?;
            set(&o, "mime", &mime.into())?;
            set(&o, "bytes", &Uint8Array::from(img.bytes.as_slice()))?;
            out.push(&o);
        }
        Ok(out.into())
    }

    /// The arrays entry `id` is drawn from (see `DrawArrays`).
    #[wasm_bindgen(js_name = drawArrays, unchecked_return_type = "DrawArrays")]
    pub fn draw_arrays(&self, id: u32) -> JsResult<JsValue> {
        Ok(draw_object(&DrawArrays::of(self.inner.get(id)?.mesh()))?.into())
    }
}

/// A `DrawArrays` object of typed arrays copied out of WASM memory.
pub(super) fn draw_object(d: &DrawArrays) -> crate::Result<Object> {
    let o = Object::new();
    set(&o, "positions", &Float32Array::from(d.positions.as_slice()))?;
    set(&o, "normals", &Float32Array::from(d.normals.as_slice()))?;
    if let Some(uvs) = &d.uvs {
        set(&o, "uvs", &Float32Array::from(uvs.as_slice()))?;
    }
    if let Some(colors) = &d.colors {
        set(&o, "colors", &Float32Array::from(colors.as_slice()))?;
    }
    set(&o, "indices", &Uint32Array::from(d.indices.as_slice()))?;
    if let Some(map) = &d.vertex_map {
        set(&o, "vertexMap", &Uint32Array::from(map.as_slice()))?;
    }
    set(&o, "groups", &Uint32Array::from(d.groups.as_slice()))?;
    set(&o, "bounds", &Float64Array::from(d.bounds.to_array().as_slice()))?;
    Ok(o)
}
