//! The drive in Foxglove's well-known schemas, JSON-encoded (docs/services.md,
//! "Foxglove"), for the MCAP export and the live bridge: `foxglove.LocationFix`
//! for fusiond's and deadreckond's positions (degrees; the ENU position
//! covariance from fusiond's sigmas) and `foxglove.FrameTransform` for the
//! vehicle pose (body frame b: right, forward, up) in a local ENU `world`
//! frame whose origin is the first navigation fix, so a log opens in the Map
//! and 3D panels. Decimated to what a viewer needs. Pure: records in, JSON out.
use crate::ViewChannel;
use ldvnav_log::Record;
use ldvnav_types::{dr_flags, nav_flags};
use nav_core::earth::enu_offset;
use nav_core::rotation::{q_nb_from_euler, Euler};
use nav_core::Geodetic;
use serde_json::{json, Value};

/// Schema name of a position.
pub const LOCATION_FIX: &str = "foxglove.LocationFix";
/// Schema name of a pose.
pub const FRAME_TRANSFORM: &str = "foxglove.FrameTransform";
/// The local ENU frame the pose is given in.
pub const WORLD_FRAME: &str = "world";
/// The vehicle's body frame (the IMU's right-forward-up axes).
pub const VEHICLE_FRAME: &str = "vehicle";
/// Default rate of the well-known channels, Hz.
pub const DEFAULT_RATE_HZ: f64 = 10.0;

/// The channels, in the index order of [`GeoViews::push`]'s output.
pub const CHANNELS: [ViewChannel; 3] = [
    ViewChannel {
        topic: "/fusiond/location",
        schema: LOCATION_FIX,
    },
    ViewChannel {
        topic: "/deadreckond/location",
        schema: LOCATION_FIX,
    },
    ViewChannel {
        topic: "/tf",
        schema: FRAME_TRANSFORM,
    },
];

/// The JSON schema of `schema` (one of [`LOCATION_FIX`], [`FRAME_TRANSFORM`]).
pub fn json_schema(schema: &str) -> Value {
    let time = json!({"type": "object", "properties": {
        "sec": {"type": "integer", "minimum": 0},
        "nsec": {"type": "integer", "minimum": 0, "maximum": 999_999_999}}});
    let xyz = |names: &[&str]| {
        let p: serde_json::Map<String, Value> = names
            .iter()
            .map(|n| (n.to_string(), json!({"type": "number"})))
            .collect();
        json!({"type": "object", "properties": p})
    };
    if schema == FRAME_TRANSFORM {
        json!({"title": FRAME_TRANSFORM, "type": "object", "properties": {
            "timestamp": time,
            "parent_frame_id": {"type": "string"},
            "child_frame_id": {"type": "string"},
            "translation": xyz(&["x", "y", "z"]),
            "rotation": xyz(&["x", "y", "z", "w"])}})
    } else {
        json!({"title": LOCATION_FIX, "type": "object", "properties": {
            "timestamp": time,
            "frame_id": {"type": "string"},
            "latitude": {"type": "number"},
            "longitude": {"type": "number"},
            "altitude": {"type": "number"},
            "position_covariance": {"type": "array", "items": {"type": "number"},
                "minItems": 9, "maxItems": 9},
            "position_covariance_type": {"type": "integer", "enum": [0, 1, 2, 3]}}})
    }
}

/// Turns navigation records into well-known messages at most `rate_hz`
/// per channel (on the vehicle's clock, `t_nav_us`).
#[derive(Debug, Clone)]
pub struct GeoViews {
    period_us: u64,
    origin: Option<Geodetic>,
    last_us: [Option<u64>; 3],
}

impl GeoViews {
    /// Channels at most `rate_hz` (> 0) each.
    pub fn new(rate_hz: f64) -> Self {
        Self {
            period_us: (1e6 / rate_hz) as u64,
            origin: None,
            last_us: [None; 3],
        }
    }

    /// The local frame's origin (the first navigation fix), once seen.
    pub fn origin(&self) -> Option<Geodetic> {
        self.origin
    }

    fn due(&mut self, ch: usize, t_us: u64) -> bool {
        if self.last_us[ch].is_some_and(|l| t_us < l + self.period_us) {
            return false;
        }
        self.last_us[ch] = Some(t_us);
        true
    }

    /// The well-known messages of `r` (channel index into [`CHANNELS`],
    /// JSON message) stamped `wall_ns`; none for alignment, non-finite or
    /// decimated records.
    pub fn push(&mut self, r: &Record, wall_ns: u64) -> Vec<(usize, Value)> {
        let stamp = json!({"sec": wall_ns / 1_000_000_000, "nsec": wall_ns % 1_000_000_000});
        let mut out = Vec::new();
        match r {
            Record::Nav(m) => {
                let pos = Geodetic {
                    lat_rad: m.lat_rad,
                    lon_rad: m.lon_rad,
                    h_m: m.h_m,
                };
                let finite = [pos.lat_rad, pos.lon_rad, pos.h_m]
                    .iter()
                    .chain(&m.euler_rad)
                    .all(|x| x.is_finite());
                if m.flags & nav_flags::ALIGNED == 0 || !finite {
                    return out;
                }
                let origin = *self.origin.get_or_insert(pos);
                if self.due(0, m.t_nav_us) {
                    let mut cov = [0.0; 9];
                    for k in 0..3 {
                        cov[4 * k] = m.sigma_pos_m[k] * m.sigma_pos_m[k];
                    }
                    out.push((0, fix(&stamp, &pos, Some(cov))));
                }
                if self.due(2, m.t_nav_us) {
                    let d = enu_offset(&origin, &pos);
                    let e = Euler {
                        roll: m.euler_rad[0],
                        pitch: m.euler_rad[1],
                        yaw: m.euler_rad[2],
                    };
                    let q = q_nb_from_euler(&e);
                    out.push((
                        2,
                        json!({"timestamp": stamp,
                            "parent_frame_id": WORLD_FRAME, "child_frame_id": VEHICLE_FRAME,
                            "translation": {"x": d[0], "y": d[1], "z": d[2]},
                            "rotation": {"x": q.i, "y": q.j, "z": q.k, "w": q.w}}),
                    ));
                }
            }
            Record::Dr(m) => {
                let pos = Geodetic {
                    lat_rad: m.lat_rad,
                    lon_rad: m.lon_rad,
                    h_m: m.h_m,
                };
                let finite =
                    pos.lat_rad.is_finite() && pos.lon_rad.is_finite() && pos.h_m.is_finite();
                if m.flags & dr_flags::INITIALISED != 0 && finite && self.due(1, m.t_nav_us) {
                    out.push((1, fix(&stamp, &pos, None)));
                }
            }
            _ => {}
        }
        out
    }
}

/// A `foxglove.LocationFix` of `pos` (covariance: diagonal known, or unknown).
fn fix(stamp: &Value, pos: &Geodetic, cov_enu: Option<[f64; 9]>) -> Value {
    json!({"timestamp": stamp, "frame_id": VEHICLE_FRAME,
        "latitude": pos.lat_rad.to_degrees(), "longitude": pos.lon_rad.to_degrees(),
        "altitude": pos.h_m,
        "position_covariance": cov_enu.unwrap_or([0.0; 9]),
        "position_covariance_type": if cov_enu.is_some() { 2 } else { 0 }})
}

#[cfg(test)]
mod tests {
    use super::*;
    use ldvnav_types::NavStateMsg;

    fn nav(t_ms: u64, east_m: f64, yaw: f64) -> Record {
        let lat0: f64 = 0.5;
        let r = nav_core::earth::radii(lat0);
        Record::Nav(NavStateMsg {
            flags: nav_flags::ALIGNED,
            t_nav_us: t_ms * 1000,
            lat_rad: lat0,
            lon_rad: 2.0 + east_m / ((r.rn + 10.0) * lat0.cos()),
            h_m: 10.0,
            euler_rad: [0.01, -0.02, yaw],
            sigma_pos_m: [0.1, 0.2, 0.3],
            ..Default::default()
        })
    }

    #[test]
    fn views_skip_the_alignment_decimate_and_give_the_enu_pose() {
        let mut g = GeoViews::new(10.0);
        let mut aligning = nav(0, 0.0, 0.0);
        if let Record::Nav(m) = &mut aligning {
            m.flags = 0;
        }
        assert!(
            g.push(&aligning, 1).is_empty(),
            "no view before the alignment"
        );
        let mut nan = nav(0, 0.0, 0.0);
        if let Record::Nav(m) = &mut nan {
            m.lat_rad = f64::NAN;
        }
        assert!(g.push(&nan, 1).is_empty(), "none of a non-finite fix");
        let out = g.push(&nav(1000, 0.0, 0.3), 5_000_000_123);
        assert_eq!(out.iter().map(|x| x.0).collect::<Vec<_>>(), [0, 2]);
        let fix = &out[0].1;
        assert_eq!(fix["timestamp"]["sec"], 5);
        assert_eq!(fix["timestamp"]["nsec"], 123);
        assert_eq!(fix["latitude"].as_f64().unwrap(), 0.5f64.to_degrees());
        assert_eq!(fix["position_covariance_type"], 2);
        let cov: Vec<f64> = serde_json::from_value(fix["position_covariance"].clone()).unwrap();
        assert!((cov[0] - 0.01).abs() < 1e-15 && (cov[4] - 0.04).abs() < 1e-15);
        assert!((cov[8] - 0.09).abs() < 1e-15 && cov[1] == 0.0);
        // 50 ms later: decimated; 100 ms later: 12 m east, yawed.
        assert!(g.push(&nav(1050, 6.0, 0.3), 0).is_empty());
        let out = g.push(&nav(1100, 12.0, 0.3), 0);
        let t = &out[1].1["translation"];
        assert!((t["x"].as_f64().unwrap() - 12.0).abs() < 1e-3, "{t}");
        assert!(t["y"].as_f64().unwrap().abs() < 1e-3 && t["z"].as_f64().unwrap().abs() < 1e-3);
        let q = &out[1].1["rotation"];
        let want = q_nb_from_euler(&Euler {
            roll: 0.01,
            pitch: -0.02,
            yaw: 0.3,
        });
        assert_eq!(q["w"].as_f64().unwrap(), want.w);
        assert_eq!(q["z"].as_f64().unwrap(), want.k);
        assert_eq!(out[1].1["parent_frame_id"], WORLD_FRAME);
        // A dead-reckoned position before it is initialised: none.
        let dr = Record::Dr(ldvnav_types::DrMsg::default());
        assert!(g.push(&dr, 0).is_empty());
    }

    #[test]
    fn the_schemas_name_the_well_known_fields() {
        let f = json_schema(LOCATION_FIX);
        for k in ["timestamp", "frame_id", "latitude", "longitude", "altitude"] {
            assert!(f["properties"].get(k).is_some(), "{k}");
        }
        let t = json_schema(FRAME_TRANSFORM);
        for k in [
            "parent_frame_id",
            "child_frame_id",
            "translation",
            "rotation",
        ] {
            assert!(t["properties"].get(k).is_some(), "{k}");
        }
    }
}
