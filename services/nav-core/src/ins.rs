//! The push API of the core: feed IMU epochs in time order, read the state.
//! Phases: coarse alignment (first `coarse_s`), fine alignment (until
//! `static_s`), then free-inertial navigation with the estimated biases
//! removed and the covariance propagated (the aided filters build on this).
use crate::align::{self, CoarseAccumulator, FineAlign, FineAlignConfig};
use crate::error::NavError;
use crate::error_model::{self, Mat15};
use crate::kf::Kf;
use crate::mech::Strapdown;
use crate::rotation::{euler_from_c_nb, Euler};
use crate::types::{Geodetic, ImuIncrement, NavState, Vec3};

/// Configuration of [`Ins`].
#[derive(Debug, Clone, Copy)]
pub struct InsConfig {
    /// Known position during the static start.
    pub init_pos: Geodetic,
    /// Length of the static start used for alignment, s.
    pub static_s: f64,
    /// Part of it used for the analytic coarse alignment, s.
    pub coarse_s: f64,
    /// Largest accepted IMU interval, s; longer gaps are rejected as bad samples.
    pub max_dt_s: f64,
    /// Fine-alignment filter settings.
    pub fine: FineAlignConfig,
}

impl InsConfig {
    /// Defaults for a 200 Hz navigation-grade IMU with a 15-minute static start.
    pub fn new(init_pos: Geodetic) -> Self {
        Self {
            init_pos,
            static_s: 900.0,
            coarse_s: 60.0,
            max_dt_s: 0.1,
            fine: FineAlignConfig::default(),
        }
    }

    /// Check ranges; the error names the field.
    pub fn validate(&self) -> Result<(), NavError> {
        let bad = |field: &'static str, reason: &str| {
            Err(NavError::Config {
                field,
                reason: reason.into(),
            })
        };
        if !self.init_pos.is_finite() || self.init_pos.lat_rad.abs() > 1.5 {
            return bad("init_pos", "latitude must be finite and within +/-86 deg");
        }
        if !positive(self.coarse_s) {
            return bad("coarse_s", "must be > 0");
        }
        if self.static_s.is_nan() || self.static_s < self.coarse_s {
            return bad("static_s", "must be >= coarse_s");
        }
        if !positive(self.max_dt_s) || self.max_dt_s > 1.0 {
            return bad("max_dt_s", "must be in (0, 1] s");
        }
        if !positive(self.fine.zupt_sigma_mps) {
            return bad("fine.zupt_sigma_mps", "must be > 0");
        }
        Ok(())
    }
}

/// The rule every IMU sample passes before it may touch any state: finite,
/// `0 < dt <= max_dt`, time strictly after the previous accepted sample.
pub fn check_imu(s: &ImuIncrement, last_t_s: Option<f64>, max_dt_s: f64) -> Result<(), NavError> {
    if !s.is_finite() {
        return Err(NavError::NonFinite {
            what: "IMU sample",
            t_s: s.t_s,
        });
    }
    if !positive(s.dt_s) || s.dt_s > max_dt_s {
        return Err(NavError::BadInterval {
            t_s: s.t_s,
            dt_s: s.dt_s,
            max_s: max_dt_s,
        });
    }
    if let Some(prev) = last_t_s {
        if s.t_s <= prev {
            return Err(NavError::NonMonotonic {
                t_s: s.t_s,
                prev_s: prev,
            });
        }
    }
    Ok(())
}

/// True for a finite number above zero.
fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

/// Navigation phase.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// Accumulating for the analytic alignment.
    Coarse,
    /// Zero-velocity fine alignment.
    Fine,
    /// Navigating (free inertial at this layer).
    Navigating,
}

/// Snapshot returned by [`Ins::state`].
#[derive(Debug, Clone, Copy)]
pub struct InsState {
    /// Phase.
    pub phase: Phase,
    /// Navigation state (meaningful from the fine phase on).
    pub nav: NavState,
    /// Euler angles of `nav`.
    pub euler: Euler,
    /// Estimated gyro bias, rad/s.
    pub bias_g_b: Vec3,
    /// Estimated accelerometer bias, m/s^2.
    pub bias_a_b: Vec3,
    /// Epochs accepted / rejected.
    pub accepted: u64,
    /// Rejected samples (non-finite, bad interval, out of order).
    pub rejected: u64,
}

// One Stage lives inside each Ins; keeping the variants unboxed means no
// allocation at phase changes.
#[allow(clippy::large_enum_variant)]
#[derive(Clone)]
enum Stage {
    Coarse(CoarseAccumulator),
    Fine(FineAlign),
    Nav {
        sd: Strapdown,
        kf: Kf<{ crate::idx::N_SINS }>,
    },
}

/// The inertial navigator with its static alignment.
#[derive(Clone)]
pub struct Ins {
    cfg: InsConfig,
    qc: Mat15,
    stage: Stage,
    t0_s: Option<f64>,
    last_t_s: Option<f64>,
    bias_g_b: Vec3,
    bias_a_b: Vec3,
    accepted: u64,
    rejected: u64,
}

impl Ins {
    /// New navigator; fails with the offending field named.
    pub fn new(cfg: InsConfig) -> Result<Self, NavError> {
        cfg.validate()?;
        Ok(Self {
            qc: error_model::q_continuous(&cfg.fine.noise),
            cfg,
            stage: Stage::Coarse(CoarseAccumulator::default()),
            t0_s: None,
            last_t_s: None,
            bias_g_b: Vec3::zeros(),
            bias_a_b: Vec3::zeros(),
            accepted: 0,
            rejected: 0,
        })
    }

    /// Check a sample before it may touch any state.
    fn check(&self, s: &ImuIncrement) -> Result<(), NavError> {
        check_imu(s, self.last_t_s, self.cfg.max_dt_s)
    }

    /// The aligned strapdown and covariance, once navigating.
    pub fn aligned(&self) -> Option<(Strapdown, Mat15)> {
        match &self.stage {
            Stage::Nav { sd, kf } => Some((sd.clone(), kf.p)),
            _ => None,
        }
    }

    /// Push one IMU epoch. A rejected sample leaves the state untouched.
    pub fn push_imu(&mut self, s: &ImuIncrement) -> Result<(), NavError> {
        if let Err(e) = self.check(s) {
            self.rejected += 1;
            return Err(e);
        }
        self.last_t_s = Some(s.t_s);
        self.accepted += 1;
        let t0 = *self.t0_s.get_or_insert(s.t_s - s.dt_s);
        let elapsed = s.t_s - t0;
        match &mut self.stage {
            Stage::Coarse(acc) => {
                acc.push(s);
                if elapsed >= self.cfg.coarse_s - 1e-9 {
                    let c_nb = acc.solve(&self.cfg.init_pos)?;
                    let fine = FineAlign::new(&c_nb, self.cfg.init_pos, s.t_s, self.cfg.fine);
                    self.stage = Stage::Fine(fine);
                }
            }
            Stage::Fine(fine) => {
                fine.push(s);
                self.bias_g_b = fine.bias_g_b;
                self.bias_a_b = fine.bias_a_b;
                if elapsed >= self.cfg.static_s - 1e-9 {
                    let Stage::Fine(fine) = std::mem::replace(
                        &mut self.stage,
                        Stage::Coarse(CoarseAccumulator::default()),
                    ) else {
                        unreachable!("matched Fine above")
                    };
                    let (sd, p, bg, ba) = fine.into_parts();
                    self.bias_g_b = bg;
                    self.bias_a_b = ba;
                    self.stage = Stage::Nav { sd, kf: Kf::new(p) };
                }
            }
            Stage::Nav { sd, kf } => {
                let inc = align::correct(s, &self.bias_g_b, &self.bias_a_b);
                let s0 = *sd.state();
                sd.update(&inc);
                let f_n = s0.c_nb() * inc.d_v_b / inc.dt_s;
                let f = error_model::f_matrix(&s0.c_nb(), &s0.v_n, &s0.pos, &f_n);
                let (phi, qd) = error_model::discretise(&f, &self.qc, inc.dt_s);
                kf.predict(&phi, &qd);
            }
        }
        Ok(())
    }

    /// Current phase.
    pub fn phase(&self) -> Phase {
        match self.stage {
            Stage::Coarse(_) => Phase::Coarse,
            Stage::Fine(_) => Phase::Fine,
            Stage::Nav { .. } => Phase::Navigating,
        }
    }

    /// Error covariance (None during coarse alignment).
    pub fn covariance(&self) -> Option<&Mat15> {
        match &self.stage {
            Stage::Coarse(_) => None,
            Stage::Fine(f) => Some(f.covariance()),
            Stage::Nav { kf, .. } => Some(&kf.p),
        }
    }

    /// Snapshot of the state.
    pub fn state(&self) -> InsState {
        let nav = match &self.stage {
            Stage::Coarse(_) => NavState {
                t_s: self.last_t_s.unwrap_or(0.0),
                q_nb: nalgebra::UnitQuaternion::identity(),
                v_n: Vec3::zeros(),
                pos: self.cfg.init_pos,
            },
            Stage::Fine(f) => *f.state(),
            Stage::Nav { sd, .. } => *sd.state(),
        };
        InsState {
            phase: self.phase(),
            euler: euler_from_c_nb(&nav.c_nb()),
            nav,
            bias_g_b: self.bias_g_b,
            bias_a_b: self.bias_a_b,
            accepted: self.accepted,
            rejected: self.rejected,
        }
    }
}
