//! The fusion engine: validated, time-ordered inputs into the navigator,
//! messages out. Pure: the caller passes the reception clock (`now_ns`) and
//! takes the messages; no I/O, IPC or clock reads here. Rules:
//! docs/services.md ("Input checks", "Input order", "Gaps", "Degraded modes").
use crate::config::{model_kind, FusionConfig};
use crate::inputs::{imu_ok, ldv_ok};
pub use crate::inputs::{ImuIn, LdvIn};
use crate::msgs;
use crate::reorder::{MergeConfig, Merger, Released};
use crate::timeguard::{Guarded, TimeGuard};
use crate::FusionError;
use ldvnav_types::{ldv_flags, nav_flags, ImuSample, LdvSample};
use nav_core::calib::LdvModelKind;
use nav_core::ldv_filter::LdvCounters;
use nav_core::navigator::{Navigator, NavigatorConfig};
use nav_core::stationary::{StationaryConfig, StationaryDetector};
use nav_core::{ImuIncrement, Phase, Vec3};
use std::collections::VecDeque;

mod gaps;
mod ldv;
mod query;
mod status;
use gaps::{LdvWitness, REST_SPEED_MPS};
use query::add_counters;
pub use status::StreamCounts;

/// A message to publish (sequence number and publication time still to fill).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Out {
    /// `ldvnav/nav`.
    Nav(ldvnav_types::NavStateMsg),
    /// `ldvnav/velocity`.
    Velocity(ldvnav_types::VelocityMsg),
    /// `ldvnav/calibration`.
    Calibration(ldvnav_types::CalibrationMsg),
}

/// Engine counters (totals since start).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct EngineCounters {
    /// IMU samples accepted by the input checks.
    pub imu_ok: u64,
    /// LDV readings accepted by the input checks.
    pub ldv_ok: u64,
    /// Samples refused by the input checks.
    pub invalid: u64,
    /// IMU gaps bridged at constant rate.
    pub bridged: u64,
    /// Navigator restarts (IMU gap too long to bridge).
    pub resets: u64,
    /// IMU gaps during a static alignment that only cost their samples.
    pub gaps_at_rest: u64,
    /// Alignments abandoned because the vehicle moved.
    pub align_restarts: u64,
    /// LDV readings that came before the first IMU sample.
    pub before_imu: u64,
    /// Speed readings of the other kind than `[speed] sensor` (a wheel
    /// odometer's when configured for an LDV, or the reverse), also in `invalid`.
    pub wrong_speed_kind: u64,
}

/// The engine.
pub struct Fusion {
    cfg: FusionConfig,
    nav_cfg: NavigatorConfig,
    model: LdvModelKind,
    /// `[speed] sensor` is a wheel odometer.
    odometer: bool,
    nav: Option<Navigator>,
    det: StationaryDetector<100>,
    merger: Merger<ImuIn, LdvIn>,
    t0_us: Option<u64>,
    last_pushed_us: Option<i64>,
    /// The LDV readings received since the last IMU epoch was stepped
    /// (what the LDV saw during an IMU gap).
    witness: LdvWitness,
    out: VecDeque<Out>,
    epochs: u64,
    last_imu_rx_ns: Option<u64>,
    /// Reception time of the last IMU epoch the navigation used.
    last_imu_used_ns: Option<u64>,
    last_ldv_rx_ns: Option<u64>,
    imu_guard: TimeGuard<ImuIn>,
    ldv_guard: TimeGuard<LdvIn>,
    imu_lost: bool,
    ldv_lost: bool,
    from_file: bool,
    last_cal_us: Option<i64>,
    last_cal_values: [f64; 8],
    nis_sum: f64,
    /// LDV inputs the navigator queued (its window not yet covered by IMU
    /// epochs), for the velocity message once it uses them.
    pending_ldv: [Option<LdvIn>; PENDING_LDV],
    nis_n: u64,
    /// Counters.
    pub counters: EngineCounters,
    /// The filter counters of navigations ended by a restart.
    carried: LdvCounters,
    /// Generation of the last successful save, for the calibration message.
    pub saved_generation: u64,
    /// The last save failed.
    pub save_failed: bool,
    /// The previous status report's counts ([`Fusion::report`]).
    report_memory: status::ReportMemory,
}

impl Fusion {
    /// New engine; `prior` is a loaded calibration (None: the configured defaults).
    pub fn new(
        cfg: &FusionConfig,
        prior: Option<&nav_io::store::StoredCalibration>,
    ) -> Result<Self, FusionError> {
        cfg.validate()?;
        let mut nav_cfg = cfg.navigator()?;
        if let Some(p) = prior {
            crate::persist::apply_prior(&mut nav_cfg.ldv, p);
        }
        // Fail at start-up, not at the first stop.
        Navigator::new(nav_cfg)?;
        let t = &cfg.timing;
        let ms = |x: f64| (x * 1000.0).round() as i64;
        Ok(Self {
            model: model_kind(&cfg.filter.model)?,
            odometer: cfg.speed_sensor()? == nav_core::settings::SpeedSensor::WheelOdometer,
            nav_cfg,
            nav: None,
            det: StationaryDetector::new(StationaryConfig {
                speed_max: REST_SPEED_MPS,
                ..StationaryConfig::default()
            }),
            merger: Merger::new(MergeConfig {
                window_ns: (t.reorder_window_ms * 1e6) as u64,
                ldv_min_interval_us: ms(t.ldv_min_interval_ms),
                imu_capacity: 2048,
                ldv_capacity: 1024,
                // The navigator's history reaches 0.64 s back; half a
                // second leaves room for the INS window.
                ldv_late_horizon_us: if nav_cfg.ldv.timing.estimate {
                    500_000
                } else {
                    0
                },
            }),
            t0_us: None,
            last_pushed_us: None,
            witness: LdvWitness::default(),
            out: VecDeque::with_capacity(64),
            epochs: 0,
            last_imu_rx_ns: None,
            last_imu_used_ns: None,
            last_ldv_rx_ns: None,
            imu_guard: TimeGuard::new(guard_step_us(cfg), IMU_RESET_AFTER),
            ldv_guard: TimeGuard::new(guard_step_us(cfg), LDV_RESET_AFTER),
            imu_lost: false,
            ldv_lost: false,
            from_file: prior.is_some(),
            last_cal_us: None,
            last_cal_values: [f64::NAN; 8],
            nis_sum: 0.0,
            pending_ldv: [None; PENDING_LDV],
            nis_n: 0,
            counters: EngineCounters::default(),
            carried: LdvCounters::default(),
            saved_generation: prior.map_or(0, |p| p.generation),
            save_failed: false,
            report_memory: status::ReportMemory::default(),
            cfg: cfg.clone(),
        })
    }

    /// Offer an IMU sample received at `now_ns`.
    pub fn push_imu(&mut self, s: &ImuSample, now_ns: u64) {
        self.last_imu_rx_ns = Some(now_ns);
        if !imu_ok(s) {
            self.counters.invalid += 1;
            return;
        }
        self.counters.imu_ok += 1;
        let t0 = *self.t0_us.get_or_insert(s.device_t_us);
        let t_us = s.device_t_us as i64 - t0 as i64;
        match self.imu_guard.push(ImuIn { t_us, s: *s }) {
            Guarded::Pass(x) => self.merger.push_imu(x, now_ns),
            Guarded::Confirmed(a, b) => {
                self.merger.push_imu(a, now_ns);
                self.merger.push_imu(b, now_ns);
            }
            Guarded::ClockReset(x) => {
                tracing::warn!("IMU clock reset: navigation restarts on the new time base");
                self.counters.resets += 1;
                self.reset();
                self.merger.clear();
                self.ldv_guard.clear();
                self.merger.push_imu(x, now_ns);
            }
            Guarded::Held => {}
        }
        self.process(now_ns);
    }

    /// Offer an LDV reading received at `now_ns`.
    pub fn push_ldv(&mut self, s: &LdvSample, now_ns: u64) {
        self.last_ldv_rx_ns = Some(now_ns);
        if (s.flags & ldv_flags::WHEEL_ODOMETER != 0) != self.odometer {
            if self.counters.wrong_speed_kind == 0 {
                tracing::error!(
                    wheel_odometer = self.odometer,
                    "speed readings of the other sensor kind than [speed] sensor: rejected"
                );
            }
            self.counters.wrong_speed_kind += 1;
            self.counters.invalid += 1;
            return;
        }
        let ok = ldv_ok(s, self.nav_cfg.ldv.min_speed_mps);
        if !ok {
            self.counters.invalid += 1;
            return;
        }
        let Some(t0) = self.t0_us else {
            self.counters.before_imu += 1;
            return;
        };
        self.counters.ldv_ok += 1;
        let t_us = s.device_t_us as i64 + self.cfg.timing.ldv_clock_offset_us - t0 as i64;
        // Readings of an IMU gap are released after the epoch that ends it;
        // the gap rule must see them before (at reception, so readings of
        // later intervals may count too: on the side of "it moved").
        self.witness.push(t_us, s.speed_mps);
        match self.ldv_guard.push(LdvIn { t_us, s: *s }) {
            // An LDV clock reset with the IMU's going on is a clock mismatch:
            // the merger drops the readings as late and the status says so.
            Guarded::Pass(x) | Guarded::ClockReset(x) => self.merger.push_ldv(x),
            Guarded::Confirmed(a, b) => {
                self.merger.push_ldv(a);
                self.merger.push_ldv(b);
            }
            Guarded::Held => {}
        }
        self.process(now_ns);
    }

    /// Housekeeping at `now_ns`: stream timeouts (degraded modes).
    pub fn tick(&mut self, now_ns: u64) {
        let since = |t: Option<u64>| t.map_or(u64::MAX, |t| now_ns.saturating_sub(t));
        let ms = |x: f64| (x * 1e6) as u64;
        // Lost: nothing received, or nothing usable (a stopped clock, garbage).
        let timeout = ms(self.cfg.timing.imu_timeout_ms);
        self.imu_lost =
            since(self.last_imu_rx_ns) > timeout || since(self.last_imu_used_ns) > timeout;
        let ldv_lost = since(self.last_ldv_rx_ns) > ms(self.cfg.timing.ldv_timeout_ms);
        if ldv_lost != self.ldv_lost {
            if ldv_lost {
                tracing::warn!("LDV lost: inertial only");
            } else {
                tracing::info!("LDV back");
            }
        }
        self.ldv_lost = ldv_lost;
        self.merger.set_ldv_down(ldv_lost);
        self.process(now_ns);
    }

    fn process(&mut self, now_ns: u64) {
        while let Some(r) = self.merger.pop(now_ns) {
            match r {
                Released::Imu(x) => {
                    self.last_imu_used_ns = Some(now_ns);
                    self.step_imu(&x)
                }
                Released::Ldv(x) => self.step_ldv(&x),
            }
        }
    }

    fn reset(&mut self) {
        if let Some(n) = &self.nav {
            // Keep what was learnt as the next prior, and the counts.
            let st = n.state();
            self.carried = add_counters(&self.carried, &st.counters);
            if st.phase == Phase::Navigating && st.cal.is_finite() {
                self.nav_cfg.ldv.prior = st.cal;
                self.nav_cfg.ldv.prior_cov = Some(st.cal_cov);
            }
        }
        self.nav = None;
        self.pending_ldv = [None; PENDING_LDV];
        self.det = StationaryDetector::new(StationaryConfig {
            speed_max: REST_SPEED_MPS,
            ..StationaryConfig::default()
        });
        self.last_pushed_us = None;
    }

    fn step_imu(&mut self, x: &ImuIn) {
        let s = &x.s;
        let mut inc = ImuIncrement {
            t_s: x.t_us as f64 * 1e-6,
            dt_s: s.dt_s,
            d_theta_b: Vec3::from(s.d_theta_rad),
            d_v_b: Vec3::from(s.d_v_mps),
        };
        let mut flags = self.handle_gap(x, &mut inc);
        self.last_pushed_us = Some(x.t_us);
        self.witness = LdvWitness::default();
        let aligning = self
            .nav
            .as_ref()
            .is_none_or(|n| n.phase() != Phase::Navigating);
        if aligning {
            self.det.push_imu(&inc);
            if self.nav.is_some() && !self.det.is_stationary() {
                tracing::warn!("vehicle moved during the alignment: waiting for the next stop");
                self.counters.align_restarts += 1;
                self.reset();
                self.last_pushed_us = Some(x.t_us);
            }
            if self.nav.is_none() {
                if !self.det.is_stationary() {
                    return;
                }
                match Navigator::new(self.nav_cfg) {
                    Ok(n) => self.nav = Some(n),
                    Err(e) => {
                        tracing::error!("navigator: {e}");
                        return;
                    }
                }
            }
        }
        let Some(nav) = self.nav.as_mut() else { return };
        if nav.push_imu(&inc).is_err() {
            self.counters.invalid += 1;
            return;
        }
        self.emit_processed();
        let Some(nav) = self.nav.as_mut() else { return };
        self.epochs += 1;
        if self
            .epochs
            .is_multiple_of(u64::from(self.cfg.output.nav_divisor))
        {
            let st = nav.state();
            if st.phase == Phase::Navigating {
                flags |= if self.ldv_lost {
                    nav_flags::INERTIAL_ONLY
                } else {
                    nav_flags::LDV_AIDED
                };
            }
            let mut m = msgs::nav_msg(&st, nav.covariance(), flags, x.t_us.max(0) as u64);
            m.source_seq = s.seq;
            m.source_t_ns = s.t_ns;
            self.emit(Out::Nav(m));
        }
    }

    fn emit(&mut self, o: Out) {
        // The shell drains after every push; a full queue means it did not.
        if self.out.len() == self.out.capacity() {
            self.out.pop_front();
        }
        self.out.push_back(o);
    }

    /// Next message to publish.
    pub fn pop_output(&mut self) -> Option<Out> {
        self.out.pop_front()
    }
}

/// LDV inputs tracked while the navigator queues them (its queue's size).
const PENDING_LDV: usize = 32;

/// Consecutive samples behind the released time that mean a clock reset:
/// 0.1 s of either stream.
const IMU_RESET_AFTER: u32 = 20;
const LDV_RESET_AFTER: u32 = 10;

/// A step longer than the longest bridged gap is held for confirmation
/// (timeguard.rs); at least 20 ms so that one lost sample never is.
fn guard_step_us(cfg: &FusionConfig) -> i64 {
    (cfg.timing.max_bridge_ms.max(20.0) * 1e3) as i64
}
