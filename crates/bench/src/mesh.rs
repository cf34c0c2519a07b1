//! Procedural meshes for the scaling sweep: a bumpy torus of exactly 2·u·v triangles,
//! so a curve from 10k to 4M triangles needs no large file.

use glam::DVec3;

/// A torus of major radius 1 and minor radius 0.35, its tube displaced by a sum of
/// sines (so the BVH sees a surface with detail at every scale, not a smooth ring),
/// with `segments_u` × `segments_v` quads, two triangles each.
pub fn bumpy_torus(segments_u: usize, segments_v: usize) -> Vec<[DVec3; 3]> {
    let (nu, nv) = (segments_u.max(3), segments_v.max(3));
    let point = |i: usize, j: usize| {
        let u = std::f64::consts::TAU * (i % nu) as f64 / nu as f64;
        let v = std::f64::consts::TAU * (j % nv) as f64 / nv as f64;
        let bump = 0.04 * (7.0 * u).sin() * (5.0 * v).cos()
            + 0.015 * (31.0 * u + 3.0 * v).sin() * (23.0 * v).sin();
        let r = 0.35 + bump;
        let c = 1.0 + r * v.cos();
        DVec3::new(c * u.cos(), r * v.sin(), c * u.sin())
    };
    let mut tris = Vec::with_capacity(2 * nu * nv);
    for i in 0..nu {
        for j in 0..nv {
            let (a, b, c, d) = (
                point(i, j),
                point(i + 1, j),
                point(i + 1, j + 1),
                point(i, j + 1),
            );
            tris.push([a, c, b]);
            tris.push([a, d, c]);
        }
    }
    tris
}

/// Quad counts (u, v) with u ≈ 2v whose torus has as close to `triangles` as u·v
/// allows.
pub fn torus_segments(triangles: usize) -> (usize, usize) {
    let quads = (triangles / 2).max(9);
    let v = ((quads as f64 / 2.0).sqrt().round() as usize).max(3);
    let u = (quads as f64 / v as f64).round() as usize;
    (u.max(3), v)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn torus_has_the_asked_triangle_count() {
        for n in [10_000, 31_600, 1_000_000] {
            let (u, v) = torus_segments(n);
            let got = 2 * u * v;
            assert!(
                (got as f64 / n as f64 - 1.0).abs() < 0.01,
                "{n}: {u}×{v} gives {got}"
            );
        }
        let t = bumpy_torus(20, 10);
        assert_eq!(t.len(), 400);
        assert!(t
            .iter()
            .flatten()
            .all(|p| p.is_finite() && p.length() < 1.5));
    }
}
