//! Materials as Shutter models them: a diffuse albedo and an emission (glTF 2.0 §3.9).
//!
//! - albedo = `pbrMetallicRoughness.baseColorFactor`'s RGB (alpha ignored), clamped to
//!   [0, 1]; glTF's default material is white (1, 1, 1).
//! - emission = `emissiveFactor` × `KHR_materials_emissive_strength.emissiveStrength`
//!   (1 when absent).
//! - Metallic, roughness, alpha, clearcoat and the like are not modelled and ignored
//!   silently; every texture is ignored, with one warning naming the textured slots.
//! - `doubleSided` (§3.9.5, false when absent): a single-sided material's triangles
//!   exist only seen from their front, the counter-clockwise side (§3.7.2.1; a node of
//!   negative determinant reverses the winding): from the back, rays pass through them
//!   and they emit nothing ([`MeshDesc::double_sided`](crate::scene::MeshDesc::double_sided)).

use glam::DVec3;

/// A material: Shutter's albedo, emission and sidedness.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Material {
    pub(super) albedo: DVec3,
    pub(super) emission: DVec3,
    pub(super) double_sided: bool,
}

/// glTF's default material (§3.9.6: every property's default, so base colour 1, no
/// emission, and single-sided).
pub(super) const DEFAULT: Material = Material {
    albedo: DVec3::ONE,
    emission: DVec3::ZERO,
    double_sided: false,
};

/// Every material (by index) and the warnings of what was ignored: one line naming
/// every textured slot.
pub(super) fn materials(doc: &gltf::Document) -> (Vec<Material>, Vec<String>) {
    let mut textured = Vec::new();
    let out = doc
        .materials()
        .map(|m| {
            let i = m.index().unwrap_or(0);
            let pbr = m.pbr_metallic_roughness();
            let slots = [
                ("baseColorTexture", pbr.base_color_texture().is_some()),
                (
                    "metallicRoughnessTexture",
                    pbr.metallic_roughness_texture().is_some(),
                ),
                ("normalTexture", m.normal_texture().is_some()),
                ("occlusionTexture", m.occlusion_texture().is_some()),
                ("emissiveTexture", m.emissive_texture().is_some()),
            ];
            for (slot, _) in slots.iter().filter(|s| s.1) {
                textured.push(format!("materials[{i}].{slot}"));
            }
            let [r, g, b, _] = pbr.base_color_factor().map(f64::from);
            let strength = f64::from(m.emissive_strength().unwrap_or(1.0));
            Material {
                albedo: DVec3::new(r, g, b).clamp(DVec3::ZERO, DVec3::ONE),
                emission: DVec3::from_array(m.emissive_factor().map(f64::from)) * strength,
                double_sided: m.double_sided(),
            }
        })
        .collect();
    let mut warnings = Vec::new();
    if !textured.is_empty() {
        warnings.push(format!(
            "textures are ignored (Shutter uses the factors only): {}",
            textured.join(", ")
        ));
    }
    (out, warnings)
}
