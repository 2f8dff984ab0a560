//! # deadreckond: dead reckoning as the paper evaluates it, online
//!
//! Attitude from the gyros alone (started from fusiond's aligned attitude and
//! gyro bias), velocity from each LDV reading compensated with fusiond's
//! current calibration (the `full` variant of `nav_core::dr`), position
//! integrated (D.1)-(D.3). Readings fusiond flagged as outliers (`GATED`) are
//! not used; the last good one is held. While fusiond's velocity is stale
//! (fusiond stopped, restarting, hung) the raw LDV readings take its place,
//! compensated with the last calibration fusiond published, and the output
//! says so (`RAW_LDV`); fusiond's velocity takes over again as soon as it
//! comes back. Pure: the process feeds it messages.
#![forbid(unsafe_code)]
use ldvnav_types::{
    calibration_flags, dr_flags, imu_flags, nav_flags, velocity_flags, CalibrationMsg, DrMsg,
    ImuSample, NavStateMsg, VelocityMsg, SCHEMA_VERSION,
};
use nav_core::calib::{LdvCalibration, LdvModelKind};
use nav_core::dr::{DeadReckoner, DrVariant};
use nav_core::ldv_meas::MeasOptions;
use nav_core::rotation::{euler_from_c_nb, q_nb_from_euler, Euler};
use nav_core::{Geodetic, ImuIncrement, NavState, Vec3};

mod raw;

/// Samples of recent IMU device times kept to place fusiond's epochs.
const RING: usize = 512;
/// Velocity messages that may wait for their place among the IMU epochs.
const PENDING: usize = 16;
/// Raw LDV readings that may wait for their IMU epochs (a 20 ms wake-up
/// period holds 2 at 100 Hz, 100 in a 50x replay).
const RAW: usize = 128;
/// A velocity message further ahead of the latest IMU epoch than this, µs,
/// is not waiting for IMU epochs still to come (the time bases disagree,
/// e.g. after a fusiond restart): it takes effect at once.
const MAX_AHEAD_US: u64 = 100_000;

/// The measurement options a calibration message's flags give
/// (`calibration_flags`: the model and the states its filter estimates).
pub fn meas_options(flags: u32) -> MeasOptions {
    let on = |bit: u32| flags & bit != 0;
    MeasOptions {
        model: if on(calibration_flags::CARRIER_CENTRE) {
            LdvModelKind::CarrierCentre
        } else {
            LdvModelKind::Traditional
        },
        exact_rotation: !on(calibration_flags::SMALL_ANGLE),
        slip_state: on(calibration_flags::SLIP_STATE),
        pitch_state: on(calibration_flags::PITCH_STATE),
        car_states: on(calibration_flags::CAR_STATES),
    }
}

/// The dead-reckoning service logic.
pub struct DrService {
    opt: MeasOptions,
    dr: Option<DeadReckoner>,
    cal: Option<CalibrationMsg>,
    ring: [(u64, u64); RING],
    /// nav time - IMU device time, µs (from the initialising nav message).
    offset_us: Option<i64>,
    /// Velocity messages received, not yet applied (oldest first).
    pending: [Option<VelocityMsg>; PENDING],
    /// Nav time of the last IMU epoch integrated, µs.
    last_imu_t_nav_us: Option<u64>,
    /// An aligned nav message whose IMU epoch has not been seen yet.
    pending_nav: Option<NavStateMsg>,
    /// Reception time (the drivers' CLOCK_MONOTONIC stamp) of the LDV
    /// reading behind the last good velocity message, ns.
    last_velocity_rx_ns: Option<u64>,
    /// IMU time (the sum of the epochs' `dt`) received after that reading,
    /// s: the velocity's age on the vehicle's clock, whatever the replay
    /// speed and whatever fusiond's time base (a restart changes it).
    velocity_age_s: f64,
    /// Raw LDV readings (reception time ns, speed), oldest first by time.
    raw: [Option<(u64, f64)>; RAW],
    /// Whether the raw readings stand in for fusiond's velocity.
    fallback_enabled: bool,
    on_raw: bool,
    /// Velocity messages not used (outliers, invalid).
    pub skipped: u64,
    /// Raw LDV readings used while fusiond's velocity was stale.
    pub raw_used: u64,
    /// Switches to the raw readings.
    pub fallbacks: u64,
}

impl DrService {
    /// New service; `opt` are the measurement options until fusiond's
    /// first calibration message says which ones its filter uses.
    pub fn new(opt: MeasOptions) -> Self {
        Self {
            opt,
            dr: None,
            cal: None,
            ring: [(u64::MAX, 0); RING],
            offset_us: None,
            pending: [None; PENDING],
            last_imu_t_nav_us: None,
            pending_nav: None,
            last_velocity_rx_ns: None,
            velocity_age_s: 0.0,
            raw: [None; RAW],
            fallback_enabled: true,
            on_raw: false,
            skipped: 0,
            raw_used: 0,
            fallbacks: 0,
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
            // The other car states are not in CalibrationMsg (v1): the
            // lagged terms need fusiond's filtered accelerations, which
            // deadreckond has in fusiond's compensated velocity instead.
            ..LdvCalibration::default()
        }
    }

    /// fusiond's calibration changed; its flags say which measurement model
    /// it belongs to, and the readings are compensated with that model.
    pub fn push_calibration(&mut self, c: &CalibrationMsg) {
        self.cal = Some(*c);
        self.opt = meas_options(c.flags);
        let cal = self.calibration();
        if let Some(dr) = self.dr.as_mut() {
            dr.set_options(self.opt);
            dr.set_calibration(&cal, DrVariant::Full);
        }
    }

    /// The measurement options in use (from the last calibration message).
    pub fn options(&self) -> MeasOptions {
        self.opt
    }

    /// fusiond's navigation state: the first aligned one starts the dead
    /// reckoning, at its IMU epoch; if that epoch has not been seen yet it
    /// waits for it ([`DrService::push_imu`]).
    pub fn push_nav(&mut self, n: &NavStateMsg) {
        if self.dr.is_some() || n.flags & nav_flags::ALIGNED == 0 {
            return;
        }
        let Some(&(_, dev)) = self.ring.iter().find(|(s, _)| *s == n.source_seq) else {
            self.pending_nav = Some(*n);
            return;
        };
        self.pending_nav = None;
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

    /// A compensated-velocity message. It takes effect in time order among
    /// the IMU epochs, as in the offline dead reckoning (`ldvnav deadreckon`):
    /// a reading at `t_l` is applied after the first IMU epoch `t_k >= t_l`.
    /// One that already qualifies is applied now; others wait (the process
    /// drains its queues in batches, so a reading can arrive before the IMU
    /// epochs that precede it).
    pub fn push_velocity(&mut self, v: &VelocityMsg) {
        let far_ahead = self
            .last_imu_t_nav_us
            .is_some_and(|t| v.t_nav_us > t.saturating_add(MAX_AHEAD_US));
        if self.dr.is_none() || far_ahead {
            self.apply_velocity(v);
            return;
        }
        if self.pending.iter().all(Option::is_some) {
            // Full (the IMU stopped): the oldest takes effect now.
            self.apply_oldest_pending();
        }
        if let Some(slot) = self.pending.iter_mut().find(|p| p.is_none()) {
            *slot = Some(*v);
        }
        if let Some(t) = self.last_imu_t_nav_us {
            self.apply_pending_up_to(t);
        }
    }

    /// Apply the oldest waiting velocity message.
    fn apply_oldest_pending(&mut self) {
        let oldest = (0..PENDING)
            .filter(|&i| self.pending[i].is_some())
            .min_by_key(|&i| self.pending[i].map_or(u64::MAX, |v| v.t_nav_us));
        if let Some(v) = oldest.and_then(|i| self.pending[i].take()) {
            self.apply_velocity(&v);
        }
    }

    /// Apply the waiting velocity messages with `t_nav <= t_nav_us`, oldest first.
    fn apply_pending_up_to(&mut self, t_nav_us: u64) {
        loop {
            let next = (0..PENDING)
                .filter(|&i| self.pending[i].is_some_and(|v| v.t_nav_us <= t_nav_us))
                .min_by_key(|&i| self.pending[i].map_or(u64::MAX, |v| v.t_nav_us));
            let Some(v) = next.and_then(|i| self.pending[i].take()) else {
                return;
            };
            self.apply_velocity(&v);
        }
    }

    fn apply_velocity(&mut self, v: &VelocityMsg) {
        let good = v.flags & velocity_flags::VALID != 0 && v.flags & velocity_flags::GATED == 0;
        match self.dr.as_mut() {
            Some(dr) if good => {
                dr.push_ldv(v.reading_mps);
                self.last_velocity_rx_ns = Some(
                    self.last_velocity_rx_ns
                        .map_or(v.source_t_ns, |t| t.max(v.source_t_ns)),
                );
                self.velocity_age_s = 0.0;
                if self.on_raw {
                    self.on_raw = false;
                    tracing::info!("fusiond's velocity is back: raw LDV fallback off");
                }
            }
            _ => self.skipped += 1,
        }
    }

    /// One IMU epoch; returns the dead-reckoned state once started.
    /// `stale_after_us`: fusiond's velocity counts as stale once this much IMU
    /// time has been received after the reading of the last good velocity
    /// message.
    pub fn push_imu(&mut self, s: &ImuSample, stale_after_us: u64) -> Option<DrMsg> {
        self.ring[(s.seq % RING as u64) as usize] = (s.seq, s.device_t_us);
        if let Some(n) = self.pending_nav.filter(|n| n.source_seq == s.seq) {
            // The start epoch: the reckoning integrates from the next one.
            self.push_nav(&n);
            return None;
        }
        let ok = s.flags & imu_flags::VALID != 0
            && s.dt_s.is_finite()
            && s.dt_s > 0.0
            && s.d_theta_rad
                .iter()
                .chain(&s.d_v_mps)
                .all(|x| x.is_finite());
        let off = self.offset_us?;
        self.dr.as_ref()?;
        if !ok {
            return None;
        }
        let t_nav_us = (s.device_t_us as i64 + off).max(0) as u64;
        // Readings up to the previous epoch take effect before this one.
        if let Some(t_prev) = self.last_imu_t_nav_us {
            self.apply_pending_up_to(t_prev);
        }
        self.last_imu_t_nav_us = Some(t_nav_us);
        // fusiond's velocity stale: IMU time received after its reading.
        if self.last_velocity_rx_ns.is_some_and(|t| s.t_ns > t) {
            self.velocity_age_s += s.dt_s;
        }
        let stale = self.last_velocity_rx_ns.is_none()
            || self.velocity_age_s > stale_after_us as f64 * 1e-6;
        if stale && self.fallback_enabled && !self.on_raw && self.last_velocity_rx_ns.is_some() {
            self.on_raw = true;
            self.fallbacks += 1;
            tracing::warn!("fusiond's velocity stale: dead reckoning on the raw LDV readings with the last calibration");
        }
        self.apply_raw_up_to(s.t_ns);
        let dr = self.dr.as_mut()?;
        dr.push_imu(&ImuIncrement {
            t_s: s.device_t_us as f64 * 1e-6,
            dt_s: s.dt_s,
            d_theta_b: Vec3::from(s.d_theta_rad),
            d_v_b: Vec3::from(s.d_v_mps),
        });
        let st = dr.state();
        let mut flags = dr_flags::INITIALISED;
        if stale {
            flags |= dr_flags::VELOCITY_STALE;
        }
        if self.on_raw {
            flags |= dr_flags::RAW_LDV;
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

#[cfg(test)]
mod tests;
