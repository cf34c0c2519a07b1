//! Accessors read with every bound checked: the typed view of a buffer that vertices,
//! indices and animation keys come from (glTF 2.0 §3.6.2). An accessor that reaches
//! past its buffer view, or a view past its buffer, is an error naming the accessor,
//! never a panic or a short read.

use gltf::accessor::{DataType, Dimensions};

use super::document::Document;
use super::error::GltfError;

/// The number of components of `d`.
fn components(d: Dimensions) -> usize {
    match d {
        Dimensions::Scalar => 1,
        Dimensions::Vec2 => 2,
        Dimensions::Vec3 => 3,
        Dimensions::Vec4 | Dimensions::Mat2 => 4,
        Dimensions::Mat3 => 9,
        Dimensions::Mat4 => 16,
    }
}

/// The bytes of each element of `accessor` (at its stride) and its component type,
/// after checking it is dense, non-empty, has `want` components, and lies inside its
/// view and buffer.
fn elements<'d>(
    doc: &'d Document,
    accessor: &gltf::Accessor<'_>,
    want: usize,
) -> Result<(Vec<&'d [u8]>, DataType), GltfError> {
    let object = format!("accessors[{}]", accessor.index());
    let fail = |m: String| doc.error(&object, m);
    if accessor.sparse().is_some() {
        return Err(fail("sparse accessors are not read".into()));
    }
    let n = components(accessor.dimensions());
    if n != want {
        return Err(fail(format!(
            "has {n} components per element, expected {want}"
        )));
    }
    let view = accessor
        .view()
        .ok_or_else(|| fail("has no bufferView (an all-zero accessor is not read)".into()))?;
    let count = accessor.count();
    if count == 0 {
        return Err(fail("has count 0".into()));
    }
    let size = accessor.size();
    let stride = view.stride().unwrap_or(size);
    if stride < size {
        return Err(fail(format!(
            "bufferViews[{}].byteStride {stride} is less than the element size {size}",
            view.index()
        )));
    }
    let buffer = &doc.buffers[view.buffer().index()];
    let view_end = view.offset().checked_add(view.length());
    if view_end.is_none_or(|end| end > buffer.len()) {
        return Err(doc.error(
            format!("bufferViews[{}]", view.index()),
            format!(
                "bytes {}..{} lie outside buffers[{}] ({} bytes)",
                view.offset(),
                view.offset().saturating_add(view.length()),
                view.buffer().index(),
                buffer.len()
            ),
        ));
    }
    let bytes = &buffer[view.offset()..view.offset() + view.length()];
    let end = (count - 1)
        .checked_mul(stride)
        .and_then(|x| x.checked_add(accessor.offset()))
        .and_then(|x| x.checked_add(size));
    if end.is_none_or(|end| end > bytes.len()) {
        return Err(fail(format!(
            "{count} elements of {size} bytes from byte {} (stride {stride}) run past bufferViews[{}] ({} bytes): out of range",
            accessor.offset(),
            view.index(),
            bytes.len()
        )));
    }
    let list = (0..count)
        .map(|i| &bytes[accessor.offset() + i * stride..][..size])
        .collect();
    Ok((list, accessor.data_type()))
}

/// Component `k` of one element as f32: floats as stored, normalised integers mapped to
/// [0, 1] or [−1, 1] (glTF 2.0 §3.11, "Animations": c / (2ⁿ⁻¹ − 1) clamped at −1 for
/// signed types, c / (2ⁿ − 1) for unsigned).
fn component(e: &[u8], ty: DataType, k: usize) -> f32 {
    match ty {
        DataType::F32 => f32::from_le_bytes(e[4 * k..4 * k + 4].try_into().unwrap()),
        DataType::I8 => (f32::from(e[k] as i8) / 127.0).max(-1.0),
        DataType::U8 => f32::from(e[k]) / 255.0,
        DataType::I16 => {
            (f32::from(i16::from_le_bytes([e[2 * k], e[2 * k + 1]])) / 32767.0).max(-1.0)
        }
        DataType::U16 => f32::from(u16::from_le_bytes([e[2 * k], e[2 * k + 1]])) / 65535.0,
        DataType::U32 => u32::from_le_bytes(e[4 * k..4 * k + 4].try_into().unwrap()) as f32,
    }
}

/// The elements of `accessor` as `N`-component f32 vectors: floats, or (where
/// `normalized_ok`, as glTF allows for rotation keys) normalised 8- and 16-bit integers.
/// Every value is checked finite.
///
/// # Errors
/// A [`GltfError`] naming the accessor (or its view) when it is sparse, empty, of
/// another shape or component type, out of its view or buffer, or holds NaN or ±inf.
pub(super) fn read_vectors<const N: usize>(
    doc: &Document,
    accessor: &gltf::Accessor<'_>,
    normalized_ok: bool,
) -> Result<Vec<[f32; N]>, GltfError> {
    let object = format!("accessors[{}]", accessor.index());
    let (list, ty) = elements(doc, accessor, N)?;
    let ok = match ty {
        DataType::F32 => true,
        DataType::U32 => false,
        _ => normalized_ok && accessor.normalized(),
    };
    if !ok {
        return Err(doc.error(
            &object,
            format!("component type {ty:?} is not read here: expected FLOAT"),
        ));
    }
    let mut out = Vec::with_capacity(list.len());
    for (i, e) in list.iter().enumerate() {
        let v: [f32; N] = std::array::from_fn(|k| component(e, ty, k));
        if !v.iter().all(|x| x.is_finite()) {
            return Err(doc.error(&object, format!("element {i} is not finite: {v:?}")));
        }
        out.push(v);
    }
    Ok(out)
}

/// The elements of a scalar index accessor (unsigned byte, short or int).
///
/// # Errors
/// As [`read_vectors`], and for a component type other than an unsigned integer.
pub(super) fn read_indices(
    doc: &Document,
    accessor: &gltf::Accessor<'_>,
) -> Result<Vec<u32>, GltfError> {
    let (list, ty) = elements(doc, accessor, 1)?;
    list.iter()
        .map(|e| match ty {
            DataType::U8 => Ok(u32::from(e[0])),
            DataType::U16 => Ok(u32::from(u16::from_le_bytes([e[0], e[1]]))),
            DataType::U32 => Ok(u32::from_le_bytes([e[0], e[1], e[2], e[3]])),
            _ => Err(doc.error(
                format!("accessors[{}]", accessor.index()),
                format!("index component type {ty:?}: expected an unsigned integer"),
            )),
        })
        .collect()
}
