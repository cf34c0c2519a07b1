//! Writing small glTF files: a binary buffer of typed accessors and the JSON around
//! them, packed as `.glb` (glTF 2.0 §4, "GLB File Format Specification") or as `.gltf`
//! with an external `.bin`. The tests build their fixtures with it and the shipped
//! shot's generator its file; nothing else in Shutter writes glTF.

use std::fmt::Write as _;

/// A glTF under construction: the binary buffer with one buffer view per accessor.
#[derive(Clone, Debug, Default)]
pub struct GltfWriter {
    bin: Vec<u8>,
    views: Vec<String>,
    accessors: Vec<String>,
}

/// A JSON number for an f32 (finite values only; the shortest text that reads back the
/// same f32).
fn num(x: f32) -> String {
    format!("{x:?}")
}

impl GltfWriter {
    /// An empty file.
    #[must_use]
    pub fn new() -> Self {
        Self::default()
    }

    /// Append `bytes` as a buffer view (4-byte aligned) and return its index.
    fn view(&mut self, bytes: &[u8]) -> usize {
        while !self.bin.len().is_multiple_of(4) {
            self.bin.push(0);
        }
        self.views.push(format!(
            "{{\"buffer\": 0, \"byteOffset\": {}, \"byteLength\": {}}}",
            self.bin.len(),
            bytes.len()
        ));
        self.bin.extend_from_slice(bytes);
        self.views.len() - 1
    }

    /// A float accessor of `type` (`"SCALAR"`, `"VEC3"`, `"VEC4"`, …, `n` components)
    /// over `values` (a multiple of n); `min`/`max` written over its finite values, as
    /// glTF requires for positions and key times. Returns the accessor's index.
    pub fn floats(&mut self, values: &[f32], ty: &str, n: usize) -> usize {
        assert!(
            n > 0 && values.len().is_multiple_of(n),
            "{} values of {n} components",
            values.len()
        );
        let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes);
        let (mut lo, mut hi) = (vec![f32::INFINITY; n], vec![f32::NEG_INFINITY; n]);
        for e in values.chunks_exact(n) {
            for k in 0..n {
                if e[k].is_finite() {
                    lo[k] = lo[k].min(e[k]);
                    hi[k] = hi[k].max(e[k]);
                }
            }
        }
        let list = |v: &[f32]| {
            v.iter()
                .map(|&x| num(if x.is_finite() { x } else { 0.0 }))
                .collect::<Vec<_>>()
                .join(", ")
        };
        self.accessors.push(format!(
            "{{\"bufferView\": {view}, \"componentType\": 5126, \"count\": {}, \"type\": \"{ty}\", \"min\": [{}], \"max\": [{}]}}",
            values.len() / n,
            list(&lo),
            list(&hi)
        ));
        self.accessors.len() - 1
    }

    /// An unsigned-int index accessor over `indices`. Returns its index.
    pub fn indices(&mut self, indices: &[u32]) -> usize {
        let bytes: Vec<u8> = indices.iter().flat_map(|v| v.to_le_bytes()).collect();
        let view = self.view(&bytes);
        self.accessors.push(format!(
            "{{\"bufferView\": {view}, \"componentType\": 5125, \"count\": {}, \"type\": \"SCALAR\"}}",
            indices.len()
        ));
        self.accessors.len() - 1
    }

    /// An accessor written as given (JSON object text), for malformed fixtures.
    pub fn raw_accessor(&mut self, json: &str) -> usize {
        self.accessors.push(json.to_string());
        self.accessors.len() - 1
    }

    /// The JSON document: `asset`, the buffer (`uri` given, or the GLB's BIN chunk),
    /// the views and accessors, then `members` (the other top-level members, as JSON
    /// text without the outer braces, e.g. `"nodes": [...], "meshes": [...]`).
    #[must_use]
    pub fn json(&self, uri: Option<&str>, members: &str) -> String {
        let mut s = String::from(
            "{\"asset\": {\"version\": \"2.0\", \"generator\": \"shutter GltfWriter\"}",
        );
        let uri = uri.map_or(String::new(), |u| format!("\"uri\": \"{u}\", "));
        let _ = write!(
            s,
            ", \"buffers\": [{{{uri}\"byteLength\": {}}}], \"bufferViews\": [{}], \"accessors\": [{}]",
            self.bin.len(),
            self.views.join(", "),
            self.accessors.join(", ")
        );
        if !members.trim().is_empty() {
            let _ = write!(s, ", {members}");
        }
        s.push('}');
        s
    }

    /// The binary buffer.
    #[must_use]
    pub fn bin(&self) -> &[u8] {
        &self.bin
    }

    /// The `.glb`: a 12-byte header, the JSON chunk (padded with spaces) and the BIN
    /// chunk (padded with zeros).
    #[must_use]
    pub fn glb(&self, members: &str) -> Vec<u8> {
        let mut json = self.json(None, members).into_bytes();
        while !json.len().is_multiple_of(4) {
            json.push(b' ');
        }
        let mut bin = self.bin.clone();
        while !bin.len().is_multiple_of(4) {
            bin.push(0);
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
}
