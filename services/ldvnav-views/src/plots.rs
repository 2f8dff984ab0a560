//! JSON plot channels (docs/services.md, "Foxglove"): the calibration as
//! value, sigma and the ±3σ band per parameter with its converged flag,
//! the compensated velocity, fusiond's health with its alarms by name, and
//! the drivers' counters, in display units named in the field (deg, ppm, m,
//! m/s), flat enough for a Plot panel path such as
//! `/fusiond/calibration.phi_x_deg.value`.
use crate::{schema_of, stamp, ViewChannel};
use ldvnav_log::Record;
use ldvnav_types::{
    alarms, calibration_flags, driver_kind, phase, velocity_flags, CalibrationMsg, DriverStatus,
    FusionStatus, VelocityMsg,
};
use serde_json::{json, Map, Value};

/// The plot channels, in the index order of [`PlotViews::push`].
pub const CHANNELS: [ViewChannel; 4] = [
    ViewChannel {
        topic: "/fusiond/calibration",
        schema: "ldvnav.CalibrationView",
    },
    ViewChannel {
        topic: "/fusiond/velocity",
        schema: "ldvnav.VelocityView",
    },
    ViewChannel {
        topic: "/fusiond/status",
        schema: "ldvnav.StatusView",
    },
    ViewChannel {
        topic: "/drivers/status",
        schema: "ldvnav.DriverStatusView",
    },
];

/// The calibration parameters in [`CalibrationMsg`] order: the field name
/// of the view and the factor from the message's SI unit to it.
pub const PARAMS: [(&str, f64); 8] = [
    ("phi_x_deg", 180.0 / std::f64::consts::PI),
    ("phi_z_deg", 180.0 / std::f64::consts::PI),
    ("dk_ppm", 1e6),
    ("l_bg_x_m", 1.0),
    ("l_bg_y_m", 1.0),
    ("l_bg_z_m", 1.0),
    ("l_mg_x_m", 1.0),
    ("l_mg_z_m", 1.0),
];

/// [`alarms`] bits by name.
pub const ALARMS: [(u32, &str); 8] = [
    (alarms::IMU_LOST, "IMU_LOST"),
    (alarms::LDV_LOST, "LDV_LOST"),
    (alarms::CALIBRATION_FILE_BAD, "CALIBRATION_FILE_BAD"),
    (alarms::CALIBRATION_SAVE_FAILED, "CALIBRATION_SAVE_FAILED"),
    (alarms::CLOCK_MISMATCH, "CLOCK_MISMATCH"),
    (alarms::INPUT_DROPPED, "INPUT_DROPPED"),
    (alarms::MODEL_MISMATCH, "MODEL_MISMATCH"),
    (alarms::GATE_LOCKOUT, "GATE_LOCKOUT"),
];

/// The view of a calibration message.
pub fn calibration(m: &CalibrationMsg, wall_ns: u64) -> Value {
    let mut o = Map::new();
    o.insert("timestamp".into(), stamp(wall_ns));
    o.insert("t_nav_s".into(), json!(m.t_nav_us as f64 * 1e-6));
    for (i, (name, f)) in PARAMS.iter().enumerate() {
        let (v, s) = (m.values[i] * f, m.sigma[i] * f);
        o.insert(
            (*name).into(),
            json!({"value": v, "sigma": s, "minus_3sigma": v - 3.0 * s,
                "plus_3sigma": v + 3.0 * s, "converged": m.converged_mask & (1 << i) != 0}),
        );
    }
    o.insert(
        "converged".into(),
        json!(m.flags & calibration_flags::CONVERGED != 0),
    );
    o.insert(
        "from_file".into(),
        json!(m.flags & calibration_flags::FROM_FILE != 0),
    );
    o.insert("updates".into(), json!(m.updates));
    o.insert("rejected".into(), json!(m.rejected));
    o.insert("zupts".into(), json!(m.zupts));
    Value::Object(o)
}

/// The view of a compensated velocity message.
pub fn velocity(m: &VelocityMsg, wall_ns: u64) -> Value {
    let f = |b: u32| m.flags & b != 0;
    json!({"timestamp": stamp(wall_ns), "t_nav_s": m.t_nav_us as f64 * 1e-6,
        "reading_mps": m.reading_mps, "speed_g_mps": m.speed_g_mps,
        "sigma_speed_mps": m.sigma_speed_mps,
        "v_east_mps": m.v_b_n_mps[0], "v_north_mps": m.v_b_n_mps[1], "v_up_mps": m.v_b_n_mps[2],
        "valid": f(velocity_flags::VALID), "calibrated": f(velocity_flags::CALIBRATED),
        "updated": f(velocity_flags::UPDATED), "gated": f(velocity_flags::GATED),
        "zupt": f(velocity_flags::ZUPT), "low_speed": f(velocity_flags::LOW_SPEED),
        "held": f(velocity_flags::HELD)})
}

/// The view of fusiond's status.
pub fn status(m: &FusionStatus, wall_ns: u64) -> Value {
    let active: Vec<&str> = ALARMS
        .iter()
        .filter(|a| m.alarms & a.0 != 0)
        .map(|a| a.1)
        .collect();
    let phase = match m.phase {
        phase::WAITING => "waiting",
        phase::COARSE => "coarse alignment",
        phase::FINE => "fine alignment",
        phase::NAVIGATING => "navigating",
        _ => "unknown",
    };
    let tried = m.updates + m.gated;
    json!({"timestamp": stamp(wall_ns), "phase": phase, "alarms": active.join(" "),
        "alarm_bits": m.alarms, "imu_rate_hz": m.imu_rate_hz, "ldv_rate_hz": m.ldv_rate_hz,
        "updates": m.updates, "gated": m.gated,
        "gated_fraction": if tried > 0 { m.gated as f64 / tried as f64 } else { 0.0 },
        "mean_nis": m.mean_nis, "last_nis": m.last_nis, "imu_lost": m.imu_lost,
        "ldv_lost": m.ldv_lost, "late": m.late, "invalid": m.invalid,
        "duplicates": m.duplicates, "imu_gaps_bridged": m.imu_gaps_bridged})
}

/// The view of a driver's status.
pub fn driver(m: &DriverStatus, wall_ns: u64) -> Value {
    let name = match m.driver {
        driver_kind::IMU_CAN => "imu-can",
        driver_kind::LDV_SERIAL => "ldv-serial",
        _ => "unknown",
    };
    json!({"timestamp": stamp(wall_ns), "driver": name, "published": m.published,
        "received": m.received, "crc_errors": m.crc_errors, "malformed": m.malformed,
        "resyncs": m.resyncs, "counter_gaps": m.counter_gaps, "duplicates": m.duplicates,
        "link_errors": m.link_errors, "link_up": m.link_up != 0})
}

/// The JSON schema of plot channel `index` (typed from the view of a
/// default message, so it always has the view's fields).
pub fn json_schema(index: usize) -> Value {
    let sample = match index {
        0 => calibration(&CalibrationMsg::default(), 0),
        1 => velocity(&VelocityMsg::default(), 0),
        2 => status(&FusionStatus::default(), 0),
        _ => driver(&DriverStatus::default(), 0),
    };
    schema_of(CHANNELS[index.min(CHANNELS.len() - 1)].schema, &sample)
}

/// Turns records into plot messages: the velocity and the calibration at
/// most `rate_hz` each on the vehicle clock (`t_nav_us`), the statuses as
/// they come (1 Hz).
#[derive(Debug, Clone)]
pub struct PlotViews {
    period_us: u64,
    last_us: [Option<u64>; 2],
}

impl PlotViews {
    /// Velocity and calibration at most `rate_hz` (> 0) each.
    pub fn new(rate_hz: f64) -> Self {
        Self {
            period_us: (1e6 / rate_hz) as u64,
            last_us: [None; 2],
        }
    }

    fn due(&mut self, ch: usize, t_us: u64) -> bool {
        // A clock that went back (a restarted fusiond) starts the count again.
        if self.last_us[ch].is_some_and(|l| t_us >= l && t_us < l + self.period_us) {
            return false;
        }
        self.last_us[ch] = Some(t_us);
        true
    }

    /// The plot message of `r` (index into [`CHANNELS`], JSON), if any.
    pub fn push(&mut self, r: &Record, wall_ns: u64) -> Option<(usize, Value)> {
        match r {
            Record::Calibration(m) => self
                .due(0, m.t_nav_us)
                .then(|| (0, calibration(m, wall_ns))),
            Record::Velocity(m) => self.due(1, m.t_nav_us).then(|| (1, velocity(m, wall_ns))),
            Record::FusionStatus(m) => Some((2, status(m, wall_ns))),
            Record::DriverStatus(m) => Some((3, driver(m, wall_ns))),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_calibration_view_is_in_display_units_with_its_3_sigma_band() {
        let mut m = CalibrationMsg {
            t_nav_us: 2_500_000,
            converged_mask: 0b101,
            flags: calibration_flags::CONVERGED,
            updates: 7,
            ..Default::default()
        };
        m.values[0] = 0.01;
        m.sigma[0] = 1e-4;
        m.values[2] = -3e-4;
        m.sigma[2] = 1e-5;
        m.values[4] = 0.2;
        let v = calibration(&m, 1_000_000_001);
        let p = &v["phi_x_deg"];
        assert!((p["value"].as_f64().unwrap() - 0.01f64.to_degrees()).abs() < 1e-15);
        let (lo, hi) = (
            p["minus_3sigma"].as_f64().unwrap(),
            p["plus_3sigma"].as_f64().unwrap(),
        );
        assert!((hi - lo - 6e-4f64.to_degrees()).abs() < 1e-12);
        assert_eq!(p["converged"], true);
        assert!((v["dk_ppm"]["value"].as_f64().unwrap() + 300.0).abs() < 1e-9);
        assert_eq!(v["dk_ppm"]["converged"], true);
        assert_eq!(
            v["phi_z_deg"]["converged"], false,
            "unresolved stays unresolved"
        );
        assert_eq!(v["l_bg_y_m"]["value"], 0.2);
        assert_eq!(v["converged"], true);
        assert_eq!(v["t_nav_s"], 2.5);
        assert_eq!(v["timestamp"]["nsec"], 1);
    }

    #[test]
    fn statuses_name_their_alarms_and_drivers() {
        let s = status(
            &FusionStatus {
                alarms: alarms::LDV_LOST | alarms::MODEL_MISMATCH,
                phase: phase::NAVIGATING,
                updates: 90,
                gated: 10,
                ..Default::default()
            },
            0,
        );
        assert_eq!(s["alarms"], "LDV_LOST MODEL_MISMATCH");
        assert_eq!(s["phase"], "navigating");
        assert_eq!(s["gated_fraction"], 0.1);
        let d = driver(
            &DriverStatus {
                driver: driver_kind::LDV_SERIAL,
                link_up: 1,
                ..Default::default()
            },
            0,
        );
        assert_eq!(d["driver"], "ldv-serial");
        assert_eq!(d["link_up"], true);
    }

    #[test]
    fn velocity_and_calibration_are_decimated_on_the_vehicle_clock() {
        let mut p = PlotViews::new(10.0);
        let v = |t_ms: u64| {
            Record::Velocity(VelocityMsg {
                t_nav_us: t_ms * 1000,
                ..Default::default()
            })
        };
        let n = (0..100).filter(|k| p.push(&v(k * 10), 0).is_some()).count();
        assert_eq!(n, 10, "1 s of 100 Hz at 10 Hz");
        // A restarted fusiond's clock going back is not held off.
        assert!(p.push(&v(0), 0).is_some());
        let st = Record::FusionStatus(FusionStatus::default());
        assert!(p.push(&st, 0).is_some() && p.push(&st, 0).is_some());
    }

    #[test]
    fn every_field_of_a_view_is_in_its_schema() {
        let views = [
            calibration(&CalibrationMsg::default(), 0),
            velocity(&VelocityMsg::default(), 0),
            status(&FusionStatus::default(), 0),
            driver(&DriverStatus::default(), 0),
        ];
        for (i, v) in views.iter().enumerate() {
            let s = json_schema(i);
            assert_eq!(s["title"], CHANNELS[i].schema);
            for k in v.as_object().unwrap().keys() {
                assert!(
                    s["properties"].get(k).is_some(),
                    "{} {k}",
                    CHANNELS[i].topic
                );
            }
        }
    }
}
