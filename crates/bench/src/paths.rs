//! The camera paths the benchmark measures: the lab's shift and roll, an orbit, a
//! 179° turn, a 360° spin in four keys, a near-identity motion, a dolly zoom and a
//! camera far from the origin. Each is a list of keys over the shutter [0, 1].

use glam::DVec3;
use shutter_core::Key;

/// One benchmark path: a name, what it shows, and its keys (times 0 … 1).
#[derive(Clone, Debug)]
pub struct BenchPath {
    /// Short name, used in every table and file.
    pub name: &'static str,
    /// One line for the report.
    pub what: &'static str,
    /// The keys.
    pub keys: Vec<Key>,
    /// Distance from the mid-shutter eye to the subject, scene units (for the
    /// screen-space displacement of the eye error).
    pub subject_distance: f64,
}

fn key(time: f64, eye: DVec3, look: DVec3, up: DVec3, fov_deg: f64) -> Key {
    Key::look_at(time, eye, look, up, fov_deg)
}

fn v(x: f64, y: f64, z: f64) -> DVec3 {
    DVec3::new(x, y, z)
}

/// Every path, in the order of the report.
pub fn all() -> Vec<BenchPath> {
    let o = DVec3::ZERO;
    let y = DVec3::Y;
    let mut paths = Vec::new();
    paths.push(BenchPath {
        name: "shift",
        what: "the lab's shift: eye (1,1,8) → (5,1,8), looking at the origin, fov 40°",
        keys: vec![
            key(0.0, v(1.0, 1.0, 8.0), o, y, 40.0),
            key(1.0, v(5.0, 1.0, 8.0), o, y, 40.0),
        ],
        subject_distance: 9.0,
    });
    paths.push(BenchPath {
        name: "roll",
        what: "the lab's roll: up (0,1,0) → (1,0,0) at eye (1,1,8), looking at the origin",
        keys: vec![
            key(0.0, v(1.0, 1.0, 8.0), o, y, 40.0),
            key(1.0, v(1.0, 1.0, 8.0), o, DVec3::X, 40.0),
        ],
        subject_distance: 8.1,
    });
    let orbit = |deg: f64| {
        let a = deg.to_radians();
        v(8.0 * a.sin(), 1.5, 8.0 * a.cos())
    };
    paths.push(BenchPath {
        name: "orbit-90",
        what: "an orbit of 90° around the subject at radius 8, keys every 45°",
        keys: vec![
            key(0.0, orbit(0.0), o, y, 40.0),
            key(0.5, orbit(45.0), o, y, 40.0),
            key(1.0, orbit(90.0), o, y, 40.0),
        ],
        subject_distance: 8.1,
    });
    let eye = v(0.0, 0.5, 7.0);
    let turn = |deg: f64| {
        let a = deg.to_radians();
        eye + v(-a.sin(), 0.0, -a.cos())
    };
    paths.push(BenchPath {
        name: "turn-179",
        what: "a pan of 179° about +y in one segment (eye fixed at (0,0.5,7))",
        keys: vec![
            key(0.0, eye, turn(0.0), y, 40.0),
            key(1.0, eye, turn(179.0), y, 40.0),
        ],
        subject_distance: 7.0,
    });
    let spin = |deg: f64| {
        let a = deg.to_radians();
        v(a.sin(), a.cos(), 0.0)
    };
    paths.push(BenchPath {
        name: "spin-360",
        what: "a 360° roll about the view axis in four keys (0°, 120°, 240°, 360°)",
        keys: vec![
            key(0.0, eye, o, spin(0.0), 40.0),
            key(1.0 / 3.0, eye, o, spin(120.0), 40.0),
            key(2.0 / 3.0, eye, o, spin(240.0), 40.0),
            key(1.0, eye, o, spin(360.0), 40.0),
        ],
        subject_distance: 7.0,
    });
    let tiny = 1e-6_f64;
    paths.push(BenchPath {
        name: "near-identity",
        what: "a pan of 1e-6 rad (0.2″) about +y: the small-angle branches",
        keys: vec![
            key(0.0, eye, eye + v(0.0, 0.0, -1.0), y, 40.0),
            key(1.0, eye, eye + v(-tiny.sin(), 0.0, -tiny.cos()), y, 40.0),
        ],
        subject_distance: 7.0,
    });
    paths.push(BenchPath {
        name: "dolly-zoom",
        what: "a dolly zoom: eye 9 → 4.5 units while the fov widens 30° → 56.37°",
        keys: vec![
            key(0.0, v(0.0, 0.5, 9.0), o, y, 30.0),
            key(1.0, v(0.0, 0.5, 4.5), o, y, 56.373571),
        ],
        subject_distance: 6.75,
    });
    let far = v(1e5, 0.0, 1e5);
    paths.push(BenchPath {
        name: "far-1e5",
        what: "the lab's shift 1e5 units from the origin: eye (1e5+1,1,1e5+8) → (1e5+5,1,1e5+8)",
        keys: vec![
            key(0.0, far + v(1.0, 1.0, 8.0), far, y, 40.0),
            key(1.0, far + v(5.0, 1.0, 8.0), far, y, 40.0),
        ],
        subject_distance: 9.0,
    });
    paths
}

/// The paths by name, so a configuration names them without a string to mistype.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathId {
    /// `shift`.
    Shift,
    /// `roll`.
    Roll,
    /// `orbit-90`.
    OrbitNinety,
    /// `turn-179`.
    Turn179,
    /// `spin-360`.
    Spin360,
    /// `near-identity`.
    NearIdentity,
    /// `dolly-zoom`.
    DollyZoom,
    /// `far-1e5`.
    Far1e5,
}

impl PathId {
    /// Every path, in the order of [`all`].
    pub const ALL: [PathId; 8] = [
        PathId::Shift,
        PathId::Roll,
        PathId::OrbitNinety,
        PathId::Turn179,
        PathId::Spin360,
        PathId::NearIdentity,
        PathId::DollyZoom,
        PathId::Far1e5,
    ];

    /// The path's name in every table and file.
    pub const fn name(self) -> &'static str {
        match self {
            PathId::Shift => "shift",
            PathId::Roll => "roll",
            PathId::OrbitNinety => "orbit-90",
            PathId::Turn179 => "turn-179",
            PathId::Spin360 => "spin-360",
            PathId::NearIdentity => "near-identity",
            PathId::DollyZoom => "dolly-zoom",
            PathId::Far1e5 => "far-1e5",
        }
    }

    /// The path itself.
    ///
    /// # Panics
    /// Never: [`PathId::ALL`] lists the paths of [`all`] in order (the test
    /// `every_id_names_a_path`).
    pub fn path(self) -> BenchPath {
        all()
            .into_iter()
            .zip(PathId::ALL)
            .find(|(_, id)| *id == self)
            .map(|(p, _)| p)
            .expect("PathId::ALL lists the paths of paths::all")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_id_names_a_path() {
        let names: Vec<&str> = all().iter().map(|p| p.name).collect();
        let ids: Vec<&str> = PathId::ALL.iter().map(|id| id.name()).collect();
        assert_eq!(names, ids);
        for id in PathId::ALL {
            assert_eq!(id.path().name, id.name());
        }
    }
}
