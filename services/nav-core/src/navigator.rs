//! The navigator: static alignment, then SINS with LDV/NHC aiding and online
//! calibration of the LDV's scale factor, misalignment and lever arms.
//! Push API: [`Navigator::push_imu`], [`Navigator::push_ldv`], [`Navigator::state`].
//!
//! Time rules: IMU epochs strictly in time order. An LDV sample stamped
//! `t_l` describes the INS over a window centred at `tau = t_l - d(t_l)`
//! on the IMU clock (L.17): it is used as soon as the IMU epochs cover that
//! window, with the SINS taken from the history of the last epochs (L.15),
//! (L.18); one that arrives before that waits in a fixed queue; one whose
//! window starts before the oldest epoch kept is late and dropped.
use crate::aiding::{Aided, LowPasses, Readiness};
use crate::align;
use crate::error::NavError;
use crate::error_model;
use crate::gate_watch::GateWatch;
use crate::history::History;
use crate::imu_scale::ImuScale;
use crate::ins::{check_imu, Ins, Phase};
use crate::ldv_config::MAX_READINGS_PER_UPDATE;
use crate::ldv_filter::{Cov8, LdvCounters, LdvFilter, LdvOutcome};
use crate::ldv_time::ClockEstimate;
use crate::rotation::euler_from_c_nb;
use crate::row_noise::RowNoiseReport;
use crate::stationary::{StationaryConfig, StationaryDetector};
use crate::types::ImuIncrement;

pub use crate::navigator_types::{
    plausible_ldv_speed, CompensatedVelocity, LdvSample, NavigatorConfig, NavigatorState,
    Processed, MAX_LDV_SPEED_MPS,
};

/// Readings waiting for the IMU: 0.32 s of them at 100 Hz (a reading
/// stamped ahead of the IMU clock by up to that).
const QUEUE: usize = 32;

/// The navigator (`Clone`: a snapshot to replay from).
#[derive(Clone)]
pub struct Navigator {
    cfg: NavigatorConfig,
    ins: Ins,
    aided: Option<Aided>,
    queue: [Option<LdvSample>; QUEUE],
    /// The stationary detector from the start: it learns the IMU's spread
    /// at rest during the alignment (S.2) and goes on into navigation.
    det: StationaryDetector<100>,
    /// The history's storage, allocated at start-up, moved into navigation.
    spare_hist: History,
    last_t_s: Option<f64>,
    /// Time of the first accepted IMU sample: the epoch of the clock model
    /// (L.17), `t_ref`.
    first_t_s: Option<f64>,
    rejected_imu: u64,
    ldv_dropped_queue: u64,
    /// Queued readings used during a later `push_imu`, oldest first, with
    /// their outcome and compensated velocity, for [`Navigator::take_processed`].
    done: [Option<Processed>; QUEUE],
}

impl Navigator {
    /// New navigator; a bad configuration names its field.
    pub fn new(cfg: NavigatorConfig) -> Result<Self, NavError> {
        let l = &cfg.ldv;
        let pos = |field: &'static str, x: f64| {
            if x.is_finite() && x > 0.0 {
                Ok(())
            } else {
                Err(NavError::Config {
                    field,
                    reason: format!("must be finite and > 0, got {x}"),
                })
            }
        };
        // (L.3d): the slip gains' prior is fitted here, not at the end of
        // the alignment in the IMU push.
        crate::slip_prior::unit_prior();
        pos("ldv.ldv_sigma_frac", l.ldv_sigma_frac)?;
        pos("ldv.ldv_sigma_floor_mps", l.ldv_sigma_floor_mps)?;
        pos("ldv.nhc_sigma_lat_mps", l.nhc_sigma_lat_mps)?;
        pos("ldv.nhc_sigma_up_mps", l.nhc_sigma_up_mps)?;
        pos("ldv.gate_nis", l.gate_nis)?;
        pos("ldv.zupt_sigma_mps", l.zupt_sigma_mps)?;
        pos("ldv.prior_sigma.phi", l.prior_sigma.phi)?;
        pos("ldv.prior_sigma.dk", l.prior_sigma.dk)?;
        pos("ldv.prior_sigma.lever", l.prior_sigma.lever)?;
        l.timing
            .check()
            .map_err(|(field, reason)| NavError::Config { field, reason })?;
        l.imu
            .check()
            .map_err(|(field, reason)| NavError::Config { field, reason })?;
        if !(1..=MAX_READINGS_PER_UPDATE).contains(&l.readings_per_update) {
            return Err(NavError::Config {
                field: "ldv.readings_per_update",
                reason: format!(
                    "must be 1 to {MAX_READINGS_PER_UPDATE}, got {}",
                    l.readings_per_update
                ),
            });
        }
        if !l.prior.is_finite() {
            return Err(NavError::Config {
                field: "ldv.prior",
                reason: "non-finite value".into(),
            });
        }
        if !(l.min_speed_mps.is_finite() && l.min_speed_mps >= 0.0) {
            return Err(NavError::Config {
                field: "ldv.min_speed_mps",
                reason: "must be >= 0".into(),
            });
        }
        Ok(Self {
            ins: Ins::new(cfg.ins)?,
            cfg,
            aided: None,
            queue: [None; QUEUE],
            det: StationaryDetector::new(StationaryConfig {
                speed_max: 0.01,
                ..StationaryConfig::default()
            }),
            spare_hist: History::allocated(),
            last_t_s: None,
            first_t_s: None,
            rejected_imu: 0,
            ldv_dropped_queue: 0,
            done: [None; QUEUE],
        })
    }

    /// Push one IMU epoch (raw increments). A rejected sample changes nothing.
    pub fn push_imu(&mut self, s: &ImuIncrement) -> Result<(), NavError> {
        if let Err(e) = check_imu(s, self.last_t_s, self.cfg.ins.max_dt_s) {
            self.rejected_imu += 1;
            return Err(e);
        }
        self.last_t_s = Some(s.t_s);
        self.first_t_s.get_or_insert(s.t_s);
        let Some(a) = self.aided.as_mut() else {
            self.ins.push_imu(s)?;
            self.det.push_imu(s);
            if let Some((sd, p15)) = self.ins.aligned() {
                let st = self.ins.state();
                let mut filt = LdvFilter::new(&p15, self.cfg.ldv);
                // (L.17) the delay's prior describes the two stamp clocks at the first
                // sample: their rate drifts them apart from there, over the alignment too.
                filt.clock.t_ref_s = self.first_t_s.unwrap_or(sd.state().t_s);
                let mut hist = std::mem::replace(&mut self.spare_hist, History::none());
                hist.restart(sd.state());
                self.aided = Some(Aided {
                    hist,
                    sd,
                    filt,
                    bias_g_b: st.bias_g_b,
                    bias_a_b: st.bias_a_b,
                    det: self.det.clone(),
                    last_nis: 0.0,
                    velocity: CompensatedVelocity::default(),
                    lat_lp: LowPasses::new(),
                    lat_in: LowPasses::new(),
                    lat_dist: LowPasses::new(),
                    fwd_lp: LowPasses::new(),
                    fwd_in: LowPasses::new(),
                    pitch_resid: (f64::NEG_INFINITY, 0.0),
                    screen: Default::default(),
                    held: None,
                });
                self.queue = [None; QUEUE];
            }
            return Ok(());
        };
        Self::navigate_epoch(a, &mut self.queue, &mut self.done, s);
        Ok(())
    }

    /// The oldest queued reading that a `push_imu` has used since the last
    /// call (its outcome and compensated velocity), if any: the readings
    /// [`Navigator::push_ldv`] answered `Queued` for.
    pub fn take_processed(&mut self) -> Option<Processed> {
        let i = (0..QUEUE)
            .filter(|&i| self.done[i].is_some())
            .min_by(|&i, &j| {
                let t = |k: usize| self.done[k].map_or(f64::INFINITY, |d| d.sample.t_s);
                t(i).total_cmp(&t(j))
            })?;
        self.done[i].take()
    }

    /// One IMU epoch after alignment: strapdown, covariance propagation,
    /// then the queued LDV samples this epoch covers. Kept out of line so a
    /// profiler can count the navigation phase alone
    /// (`scripts/filter_instructions.sh`).
    #[inline(never)]
    fn navigate_epoch(
        a: &mut Aided,
        queue: &mut [Option<LdvSample>; QUEUE],
        done: &mut [Option<Processed>; QUEUE],
        s: &ImuIncrement,
    ) {
        // Biases, then (L.21) scale factors and non-orthogonality.
        let inc = a
            .filt
            .imu
            .correct(&align::correct(s, &a.bias_g_b, &a.bias_a_b));
        let s0 = *a.sd.state();
        if a.filt.cfg.imu.estimate {
            a.filt.couple(&ImuScale::coupling(&s0.c_nb(), &inc));
        }
        let (t0, r0) = a.sd.update(&inc);
        let f_n = s0.c_nb() * inc.d_v_b / inc.dt_s;
        let f = error_model::f_top_t(&s0.c_nb(), &s0.v_n, &s0.pos, (&t0, &r0), &f_n);
        let g = error_model::transition(&f, inc.dt_s);
        a.filt.propagate(&g, inc.dt_s);
        a.hist.push(a.sd.state(), &inc.d_theta_b);
        a.det.push_imu(&inc);
        // Queued LDV samples whose window this epoch completes, oldest first.
        loop {
            let next = (0..QUEUE)
                .filter(|&i| queue[i].is_some_and(|l| a.readiness(&l) != Readiness::Wait))
                .min_by(|&i, &j| {
                    let (ti, tj) = (
                        queue[i].map_or(0.0, |q| q.t_s),
                        queue[j].map_or(0.0, |q| q.t_s),
                    );
                    ti.total_cmp(&tj)
                });
            let Some(i) = next else { break };
            let Some(l) = queue[i].take() else { break };
            let outcome = if a.readiness(&l) == Readiness::Late {
                a.filt.counters.late += 1;
                LdvOutcome::Late
            } else {
                a.use_ldv(&l)
            };
            // Kept for `take_processed`; a caller that never takes them
            // loses the oldest.
            let slot = (0..QUEUE).find(|&k| done[k].is_none()).unwrap_or_else(|| {
                (0..QUEUE)
                    .min_by(|&i, &j| {
                        let t = |k: usize| done[k].map_or(f64::INFINITY, |d| d.sample.t_s);
                        t(i).total_cmp(&t(j))
                    })
                    .unwrap_or(0)
            });
            done[slot] = Some(Processed {
                sample: l,
                outcome,
                velocity: a.velocity,
            });
        }
        // (L.15b) a reading whose partner has not come.
        a.fuse_stale_held(a.sd.state().t_s);
    }

    /// Push one LDV reading.
    pub fn push_ldv(&mut self, l: &LdvSample) -> Result<LdvOutcome, NavError> {
        let Some(a) = self.aided.as_mut() else {
            if l.speed_mps.is_finite() {
                self.det.push_speed(l.speed_mps);
            }
            return Ok(LdvOutcome::Aligning);
        };
        if !(l.t_s.is_finite() && plausible_ldv_speed(l.speed_mps)) {
            a.filt.counters.invalid += 1;
            return Err(NavError::NonFinite {
                what: "LDV sample",
                t_s: l.t_s,
            });
        }
        match a.readiness(l) {
            Readiness::Late => {
                a.filt.counters.late += 1;
                return Err(NavError::NonMonotonic {
                    t_s: l.t_s,
                    prev_s: a.hist.span().0,
                });
            }
            Readiness::Ready => return Ok(a.use_ldv(l)),
            Readiness::Wait => {}
        }
        match self.queue.iter_mut().find(|q| q.is_none()) {
            Some(slot) => *slot = Some(*l),
            None => {
                // Full: the oldest sample gives way (counted).
                self.ldv_dropped_queue += 1;
                let oldest = (0..QUEUE).min_by(|&i, &j| {
                    let ti = self.queue[i].map_or(f64::INFINITY, |q| q.t_s);
                    let tj = self.queue[j].map_or(f64::INFINITY, |q| q.t_s);
                    ti.total_cmp(&tj)
                });
                if let Some(i) = oldest {
                    self.queue[i] = Some(*l);
                }
            }
        }
        Ok(LdvOutcome::Queued)
    }

    /// Current phase (cheaper than [`Navigator::state`]).
    pub fn phase(&self) -> Phase {
        if self.aided.is_some() {
            Phase::Navigating
        } else {
            self.ins.state().phase
        }
    }

    /// The full covariance (None during alignment), as of the last
    /// completed propagation: up to three IMU epochs old while epochs wait
    /// to be propagated together ([`LdvFilter::propagate`]). Reading it
    /// never changes later results; [`Navigator::flush_covariance`] brings it
    /// to the latest epoch.
    pub fn covariance(&self) -> Option<&crate::ldv_filter::PMat> {
        self.aided.as_ref().map(|a| a.filt.covariance())
    }

    /// Propagate the covariance epochs that wait now
    /// ([`LdvFilter::flush`]); later results then differ from those without
    /// it by the discretisation's O(T^3) only (L.11p).
    pub fn flush_covariance(&mut self) {
        if let Some(a) = self.aided.as_mut() {
            a.filt.flush();
        }
    }

    /// IMU samples rejected by the input rule.
    pub fn rejected_imu(&self) -> u64 {
        self.rejected_imu
    }

    /// LDV samples dropped because the wait queue was full.
    pub fn ldv_dropped_queue(&self) -> u64 {
        self.ldv_dropped_queue
    }

    /// Snapshot.
    pub fn state(&self) -> NavigatorState {
        match &self.aided {
            None => {
                let st = self.ins.state();
                NavigatorState {
                    phase: st.phase,
                    nav: st.nav,
                    euler: st.euler,
                    bias_g_b: st.bias_g_b,
                    bias_a_b: st.bias_a_b,
                    cal: self.cfg.ldv.prior,
                    cal_sigma: [f64::NAN; 8],
                    car_sigma: [f64::NAN; crate::idx::N_CAR],
                    cal_cov: Cov8::from_element(f64::NAN),
                    converged: [false; 8],
                    counters: LdvCounters::default(),
                    last_nis: f64::NAN,
                    velocity: CompensatedVelocity::default(),
                    row_noise: RowNoiseReport::default(),
                    clock: ClockEstimate::default(),
                    clock_sigma: [f64::NAN; 2],
                    gate: GateWatch::default(),
                    imu_scale: ImuScale::default(),
                    imu_scale_sigma: [f64::NAN; crate::idx::N_IMU_SF],
                    imu_consider: [false; crate::idx::N_IMU_SF],
                    car_consider: [false; crate::idx::N_CAR],
                }
            }
            Some(a) => {
                let nav = *a.sd.state();
                NavigatorState {
                    phase: Phase::Navigating,
                    euler: euler_from_c_nb(&nav.c_nb()),
                    nav,
                    bias_g_b: a.bias_g_b,
                    bias_a_b: a.bias_a_b,
                    cal: a.filt.cal,
                    cal_sigma: a.filt.sigma8(),
                    car_sigma: a.filt.sigma_car(),
                    cal_cov: a.filt.cov8(),
                    converged: a.filt.converged8(),
                    counters: a.filt.counters,
                    last_nis: a.last_nis,
                    velocity: a.velocity,
                    row_noise: RowNoiseReport {
                        ar: a.filt.whiten.ar(),
                        ar_order: if a.filt.whitening() {
                            a.filt.whiten.order()
                        } else {
                            0
                        },
                        ..a.filt.noise.report()
                    },
                    clock: a.filt.clock,
                    clock_sigma: a.filt.sigma_time(),
                    gate: a.filt.gate,
                    imu_scale: a.filt.imu,
                    imu_scale_sigma: a.filt.sigma_imu(),
                    imu_consider: a.filt.imu_consider(),
                    car_consider: a.filt.car_consider(),
                }
            }
        }
    }
}
