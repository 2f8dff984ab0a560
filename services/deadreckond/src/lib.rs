//! # deadreckond: dead reckoning as the paper evaluates it, online
//!
//! Attitude from the gyros alone (started from fusiond's aligned attitude and
//! gyro bias), velocity from each LDV reading compensated with fusiond's
//! current calibration (the `full` variant of `nav_core::dr`), position
//! integrated (D.1)-(D.3). Readings fusiond flagged as outliers (`GATED`) are
//! not used; the last good one is held. Pure: the process feeds it messages.
#![forbid(unsafe_code)]
use ldvnav_types::{
    dr_flags, imu_flags, nav_flags, velocity_flags, CalibrationMsg, DrMsg, ImuSample, NavStateMsg,
    VelocityMsg, SCHEMA_VERSION,
};
use nav_core::calib::LdvCalibration;
use nav_core::dr::{DeadReckoner, DrVariant};
use nav_core::ldv_meas::MeasOptions;
use nav_core::rotation::{euler_from_c_nb, q_nb_from_euler, Euler};
use nav_core::{Geodetic, ImuIncrement, NavState, Vec3};

/// Samples of recent IMU device times kept to place fusiond's epochs.
const RING: usize = 512;

/// The dead-reckoning service logic.
pub struct DrService {
    opt: MeasOptions,
    dr: Option<DeadReckoner>,
    cal: Option<CalibrationMsg>,
    ring: [(u64, u64); RING],
    /// nav time - IMU device time, µs (from the initialising nav message).
    offset_us: Option<i64>,
    last_velocity_t_us: Option<u64>,
    /// Velocity messages not used (outliers, invalid).
    pub skipped: u64,
}

impl DrService {
    /// New service; `opt` must match fusiond's measurement options.
    pub fn new(opt: MeasOptions) -> Self {
        Self {
            opt,
            dr: None,
            cal: None,
            ring: [(u64::MAX, 0); RING],
            offset_us: None,
            last_velocity_t_us: None,
            skipped: 0,
        }
    }

    fn calibration(&self) -> LdvCalibration {
        let Some(c) = &self.cal else {
            return LdvCalibration::default();
        };
        let v = &c.values;
        LdvCalibration {
            phi_x: v[0],
            phi_z: v[1],
            dk: v[2],
            l_bg_m: Vec3::new(v[3], v[4], v[5]),
            l_mg_x: v[6],
            l_mg_z: v[7],
            slip: c.slip_rad_per_mps2,
            pitch_c: c.pitch_c_rad_per_mps2,
        }
    }

    /// fusiond's calibration changed.
    pub fn push_calibration(&mut self, c: &CalibrationMsg) {
        self.cal = Some(*c);
        let cal = self.calibration();
        if let Some(dr) = self.dr.as_mut() {
            dr.set_calibration(&cal, DrVariant::Full);
        }
    }

    /// fusiond's navigation state: the first aligned one starts the dead reckoning.
    pub fn push_nav(&mut self, n: &NavStateMsg) {
        if self.dr.is_some() || n.flags & nav_flags::ALIGNED == 0 {
            return;
        }
        let Some(&(_, dev)) = self.ring.iter().find(|(s, _)| *s == n.source_seq) else {
            return; // its IMU sample not seen yet: wait for the next one
        };
        self.offset_us = Some(n.t_nav_us as i64 - dev as i64);
        let e = Euler {
            roll: n.euler_rad[0],
            pitch: n.euler_rad[1],
            yaw: n.euler_rad[2],
        };
        let init = NavState {
            t_s: dev as f64 * 1e-6,
            q_nb: q_nb_from_euler(&e),
            v_n: Vec3::zeros(),
            pos: Geodetic {
                lat_rad: n.lat_rad,
                lon_rad: n.lon_rad,
                h_m: n.h_m,
            },
        };
        self.dr = Some(DeadReckoner::new(
            init,
            Vec3::from(n.bias_g_radps),
            &self.calibration(),
            DrVariant::Full,
            self.opt,
        ));
        tracing::info!("dead reckoning started at nav time {} us", n.t_nav_us);
    }

    /// A compensated-velocity message.
    pub fn push_velocity(&mut self, v: &VelocityMsg) {
        let good = v.flags & velocity_flags::VALID != 0 && v.flags & velocity_flags::GATED == 0;
        match self.dr.as_mut() {
            Some(dr) if good => {
                dr.push_ldv(v.reading_mps);
                self.last_velocity_t_us = Some(v.t_nav_us);
            }
            _ => self.skipped += 1,
        }
    }

    /// One IMU epoch; returns the dead-reckoned state once started.
    pub fn push_imu(&mut self, s: &ImuSample, stale_after_us: u64) -> Option<DrMsg> {
        self.ring[(s.seq % RING as u64) as usize] = (s.seq, s.device_t_us);
        let ok = s.flags & imu_flags::VALID != 0
            && s.dt_s.is_finite()
            && s.dt_s > 0.0
            && s.d_theta_rad
                .iter()
                .chain(&s.d_v_mps)
                .all(|x| x.is_finite());
        let (dr, off) = (self.dr.as_mut()?, self.offset_us?);
        if !ok {
            return None;
        }
        dr.push_imu(&ImuIncrement {
            t_s: s.device_t_us as f64 * 1e-6,
            dt_s: s.dt_s,
            d_theta_b: Vec3::from(s.d_theta_rad),
            d_v_b: Vec3::from(s.d_v_mps),
        });
        let st = dr.state();
        let t_nav_us = (s.device_t_us as i64 + off).max(0) as u64;
        let mut flags = dr_flags::INITIALISED;
        if self
            .last_velocity_t_us
            .is_none_or(|t| t_nav_us.saturating_sub(t) > stale_after_us)
        {
            flags |= dr_flags::VELOCITY_STALE;
        }
        let e = euler_from_c_nb(&st.c_nb());
        Some(DrMsg {
            schema: SCHEMA_VERSION,
            flags,
            t_nav_us,
            lat_rad: st.pos.lat_rad,
            lon_rad: st.pos.lon_rad,
            h_m: st.pos.h_m,
            v_n_mps: [st.v_n[0], st.v_n[1], st.v_n[2]],
            euler_rad: [e.roll, e.pitch, e.yaw],
            distance_m: dr.distance_m(),
            calibration_updates: self.cal.map_or(0, |c| c.updates),
            ..Default::default()
        })
    }
}
