//! A small glTF 2.0 writer for tests: accessors over one binary buffer, written as `.glb`, as
//! `.gltf` with the buffer as a data URI, or as `.gltf` beside a `.bin` file.

use serde_json::{json, Value};

/// A glTF document being written: its JSON and its one buffer.
pub struct Writer {
    /// The JSON, with `buffers` filled in when it is written.
    pub json: Value,
    /// The buffer's bytes.
    pub bin: Vec<u8>,
}

impl Default for Writer {
    fn default() -> Self {
        Writer::new()
    }
}

impl Writer {
    /// An empty glTF 2.0 document.
    pub fn new() -> Self {
        Writer {
            json: json!({ "asset": { "version": "2.0", "generator": "gongbi tests" } }),
            bin: Vec::new(),
        }
    }

    /// Appends `value` to the top-level array `key`; its index.
    pub fn push(&mut self, key: &str, value: Value) -> usize {
        let array = self.json.as_object_mut().unwrap().entry(key).or_insert_with(|| json!([]));
        let array = array.as_array_mut().unwrap();
        array.push(value);
        array.len() - 1
    }

    /// A buffer view over `bytes` (4-byte aligned in the buffer); its index.
    pub fn view(&mut self, bytes: &[u8]) -> usize {
        while self.bin.len() % 4 != 0 {
            self.bin.push(0);
        }
        let offset = self.bin.len();
        self.bin.extend_from_slice(bytes);
        self.push(
            "bufferViews",
            json!({ "buffer": 0, "byteOffset": offset, "byteLength": bytes.len() }),
        )
    }

    /// A float accessor of `kind` ("SCALAR", "VEC2", "VEC3", "VEC4") over `data`, with its min
    /// and max; its index.
    pub fn floats(&mut self, data: &[f32], kind: &str) -> usize {
        let n = match kind {
            "SCALAR" => 1,
            "VEC2" => 2,
            "VEC3" => 3,
            _ => 4,
        };
        let bytes: Vec<u8> = data.iter().flat_map(|f| f.to_le_bytes()).collect();
        let view = self.view(&bytes);
        let fold = |f: fn(f32, f32) -> f32, start: f32| -> Vec<f32> {
            (0..n).map(|k| data.iter().skip(k).step_by(n).copied().fold(start, f)).collect()
        };
        let (min, max) = (fold(f32::min, f32::INFINITY), fold(f32::max, f32::NEG_INFINITY));
        let bounds = |v: Vec<f32>| -> Value {
            v.into_iter().map(|x| if x.is_finite() { json!(x) } else { json!(0.0) }).collect()
        };
        self.push(
            "accessors",
            json!({ "bufferView": view, "componentType": 5126, "count": data.len() / n,
                    "type": kind, "min": bounds(min), "max": bounds(max) }),
        )
    }

    /// An index accessor over `indices` of `component` 5121 (u8), 5123 (u16) or 5125 (u32);
    /// its index.
    pub fn indices(&mut self, indices: &[u32], component: u32) -> usize {
        let bytes: Vec<u8> = match component {
            5121 => indices.iter().map(|&i| i as u8).collect(),
            5123 => indices.iter().flat_map(|&i| (i as u16).to_le_bytes()).collect(),
            _ => indices.iter().flat_map(|&i| i.to_le_bytes()).collect(),
        };
        let view = self.view(&bytes);
        self.push(
            "accessors",
            json!({ "bufferView": view, "componentType": component, "count": indices.len(),
                    "type": "SCALAR" }),
        )
    }

    /// A mesh of one triangle primitive over `positions` and `indices` (u32), with `material`
    /// when given; its index.
    pub fn triangle_mesh(
        &mut self,
        positions: &[[f32; 3]],
        indices: &[u32],
        material: Option<usize>,
    ) -> usize {
        let flat: Vec<f32> = positions.iter().flatten().copied().collect();
        let position = self.floats(&flat, "VEC3");
        let index = self.indices(indices, 5125);
        let mut primitive = json!({ "attributes": { "POSITION": position }, "indices": index });
        if let Some(m) = material {
            primitive["material"] = json!(m);
        }
        self.push("meshes", json!({ "primitives": [primitive] }))
    }

    /// Writes `scene`'s textures (as PNG), materials (diffuse colour as `baseColorFactor`, the
    /// diffuse texture as `baseColorTexture`, a scalar `k_a` other than 1 as a 1 × 1 occlusion
    /// texture; ambient textures are not written) and meshes (one primitive each: positions,
    /// normals, the diffuse texture's uvs, vertex colours where they are not white); the glTF
    /// mesh of each of its meshes. No nodes.
    pub fn add_scene(&mut self, scene: &gongbi::Scene) -> Vec<usize> {
        let mut texture_of = std::collections::HashMap::new();
        for (i, texture) in scene.textures.iter().enumerate() {
            let png = png(texture.width, texture.height, &texture.rgba8);
            let view = self.view(&png);
            let image = self.push("images", json!({ "bufferView": view, "mimeType": "image/png" }));
            texture_of.insert(i, self.push("textures", json!({ "source": image })));
        }
        for m in &scene.materials {
            let [r, g, b] = m.diffuse;
            let mut pbr = json!({ "baseColorFactor": [r, g, b, 1.0], "metallicFactor": 0.0 });
            if let Some(t) = m.diffuse_texture {
                pbr["baseColorTexture"] = json!({ "index": texture_of[&t] });
            }
            let mut material = json!({ "name": m.name, "pbrMetallicRoughness": pbr });
            if m.ambient_factor != 1.0 && m.ambient_texture.is_none() {
                // glTF has no scalar occlusion: a 1 × 1 occlusion texture of k_a (8 bits) is one.
                let v = (m.ambient_factor * 255.0).round() as u8;
                let view = self.view(&png(1, 1, &[v, v, v, 255]));
                let image =
                    self.push("images", json!({ "bufferView": view, "mimeType": "image/png" }));
                let texture = self.push("textures", json!({ "source": image }));
                material["occlusionTexture"] = json!({ "index": texture });
            }
            self.push("materials", material);
        }
        let mut meshes = Vec::new();
        for mesh in &scene.meshes {
            let floats = |f: fn(&gongbi::scene::Vertex) -> Vec<f32>| -> Vec<f32> {
                mesh.vertices.iter().flat_map(f).collect()
            };
            let mut attributes = json!({
                "POSITION": self.floats(&floats(|v| v.position.to_vec()), "VEC3"),
                "NORMAL": self.floats(&floats(|v| v.normal.to_vec()), "VEC3"),
            });
            if scene.materials[mesh.material].diffuse_texture.is_some() {
                // gongbi's uvs, like glTF's, have (0, 0) at the image's top left.
                attributes["TEXCOORD_0"] = json!(self.floats(&floats(|v| v.uv.to_vec()), "VEC2"));
            }
            if mesh.vertices.iter().any(|v| v.color != gongbi::scene::WHITE) {
                let linear = floats(|v| {
                    let [r, g, b, _] = v.color;
                    [r, g, b]
                        .map(|c| gongbi::reference::srgb_to_linear(f32::from(c) / 255.0))
                        .to_vec()
                });
                attributes["COLOR_0"] = json!(self.floats(&linear, "VEC3"));
            }
            let indices = self.indices(&mesh.indices, 5125);
            let primitive =
                json!({ "attributes": attributes, "indices": indices, "material": mesh.material });
            meshes
                .push(self.push("meshes", json!({ "name": mesh.name, "primitives": [primitive] })));
        }
        meshes
    }

    /// Makes `nodes` the document's one scene, its default.
    pub fn scene(&mut self, nodes: &[usize]) {
        self.push("scenes", json!({ "nodes": nodes }));
        self.json["scene"] = json!(0);
    }

    /// The JSON with its buffer as `uri` (when there is a buffer).
    fn json_with_buffer(&self, uri: Option<String>) -> Value {
        let mut json = self.json.clone();
        if !self.bin.is_empty() {
            let mut buffer = json!({ "byteLength": self.bin.len() });
            if let Some(uri) = uri {
                buffer["uri"] = json!(uri);
            }
            json["buffers"] = json!([buffer]);
        }
        json
    }

    /// The document as a binary `.glb`.
    pub fn glb(&self) -> Vec<u8> {
        join_glb(&self.json_with_buffer(None), &self.bin)
    }

    /// The document as `.gltf` JSON with the buffer as a base64 data URI.
    pub fn gltf_embedded(&self) -> Vec<u8> {
        let uri = format!("data:application/octet-stream;base64,{}", base64(&self.bin));
        serde_json::to_vec_pretty(&self.json_with_buffer(Some(uri))).unwrap()
    }

    /// The document as `.gltf` JSON whose buffer is the file `bin_name` (which holds
    /// [`Writer::bin`]).
    pub fn gltf_external(&self, bin_name: &str) -> Vec<u8> {
        serde_json::to_vec_pretty(&self.json_with_buffer(Some(bin_name.to_owned()))).unwrap()
    }
}

/// A `.glb` of `json` and, unless it is empty, the binary chunk `bin`.
pub fn join_glb(json: &Value, bin: &[u8]) -> Vec<u8> {
    let mut text = serde_json::to_vec(json).unwrap();
    while text.len() % 4 != 0 {
        text.push(b' ');
    }
    let mut bin = bin.to_vec();
    while bin.len() % 4 != 0 {
        bin.push(0);
    }
    let chunks = 8 + text.len() + if bin.is_empty() { 0 } else { 8 + bin.len() };
    let mut out = Vec::new();
    out.extend_from_slice(b"glTF");
    out.extend_from_slice(&2u32.to_le_bytes());
    out.extend_from_slice(&(12 + chunks as u32).to_le_bytes());
    out.extend_from_slice(&(text.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&text);
    if !bin.is_empty() {
        out.extend_from_slice(&(bin.len() as u32).to_le_bytes());
        out.extend_from_slice(b"BIN\0");
        out.extend_from_slice(&bin);
    }
    out
}

/// A well-formed `.glb`'s JSON and binary chunk (empty without one).
pub fn split_glb(glb: &[u8]) -> (Value, Vec<u8>) {
    let word = |at: usize| u32::from_le_bytes(glb[at..at + 4].try_into().unwrap()) as usize;
    let text = word(12);
    let json = serde_json::from_slice(&glb[20..20 + text]).unwrap();
    let bin = match glb.len() > 28 + text {
        true => glb[28 + text..28 + text + word(20 + text)].to_vec(),
        false => Vec::new(),
    };
    (json, bin)
}

/// Standard base64 with padding.
pub fn base64(bytes: &[u8]) -> String {
    const ALPHABET: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let mut out = String::new();
    for chunk in bytes.chunks(3) {
        let b = [chunk[0], *chunk.get(1).unwrap_or(&0), *chunk.get(2).unwrap_or(&0)];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..4 {
            if k <= chunk.len() {
                out.push(ALPHABET[(n >> (18 - 6 * k) & 63) as usize] as char);
            } else {
                out.push('=');
            }
        }
    }
    out
}

/// A PNG of `width` × `height` RGBA texels, rows top to bottom.
pub fn png(width: u32, height: u32, rgba: &[u8]) -> Vec<u8> {
    let image = image::RgbaImage::from_raw(width, height, rgba.to_vec()).unwrap();
    let mut bytes = Vec::new();
    image.write_to(&mut std::io::Cursor::new(&mut bytes), image::ImageFormat::Png).unwrap();
    bytes
}
