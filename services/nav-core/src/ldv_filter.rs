//! The calibration filter: 15 SINS error states plus the LDV calibration
//! states (random constants), `docs/ldv-filter.md` (L.10)-(L.14).
use crate::calib::{LdvCalibration, LdvModelKind, SlipPrior};
use crate::error_model::{self, Gdyn, Mat15};
use crate::gate_watch::GateWatch;
use crate::idx::{self, at};
use crate::imu_scale::{Coupling, ImuScale};
use crate::kf::{Gated, Kf};
use crate::ldv_meas::HMat;
use crate::ldv_time::ClockEstimate;
use crate::propagate::{self, PropWork};
use crate::row_noise::RowNoise;
use crate::row_whiten::Whitener;
use crate::types::{Mat3, Vec3};
use nalgebra::{SMatrix, SVector};

/// Full state vector.
pub type XVec = SVector<f64, { idx::N }>;
pub use crate::propagate::PMat;
/// Covariance of the 8 calibration states.
pub type Cov8 = SMatrix<f64, { idx::N_CAL }, { idx::N_CAL }>;

/// Most IMU epochs propagated as one interval, eq. (L.11p): 20 ms at 200 Hz
/// (an update of ten readings at 100 Hz, (L.15b), waits for five of them).
pub const MAX_EPOCHS_AT_ONCE: u32 = 4;

pub use crate::ldv_config::{
    between_drives, LdvCounters, LdvFilterConfig, LdvOutcome, BETWEEN_DRIVES_SIGMA, NHC_SIGMA_MPS,
};

/// The filter: covariance and the calibration estimate.
#[derive(Debug, Clone)]
pub struct LdvFilter {
    kf: Kf<{ idx::N }>,
    /// Current calibration estimate.
    pub cal: LdvCalibration,
    /// Configuration.
    pub cfg: LdvFilterConfig,
    /// Counters.
    pub counters: LdvCounters,
    /// Diagonal of the continuous process noise `Qc`, eq. (F.7).
    qc_diag: SVector<f64, { idx::N_SINS }>,
    /// States in use: all of them, or the paper's 23 when the optional slip
    /// and pitch-compliance states (the last two) are off and so stay zero.
    n_active: usize,
    /// Epochs not yet propagated, eq. (L.11p): their composed `G`, total
    /// interval and number.
    pending: Option<(Gdyn, f64, u32)>,
    /// Scratch of the covariance propagation.
    work: PropWork,
    /// Measured row noise (L.10a)-(L.10d).
    pub noise: RowNoise,
    /// The NHC rows' noise model and past updates, for prewhitening (L.10h).
    pub whiten: Whitener,
    /// Estimated LDV delay and clock rate (L.17).
    pub clock: ClockEstimate,
    /// Gate lock-out watch (L.20).
    pub gate: GateWatch,
    /// Estimated IMU scale factors and non-orthogonality (L.21).
    pub imu: ImuScale,
    /// Coupling of the IMU states over the epochs not yet propagated (L.22).
    coupling: Coupling,
}

impl LdvFilter {
    /// Start from the alignment's SINS covariance and the configured prior.
    pub fn new(p15: &Mat15, cfg: LdvFilterConfig) -> Self {
        let mut p = PMat::zeros();
        p.fixed_view_mut::<15, 15>(0, 0).copy_from(p15);
        let s = &cfg.prior_sigma;
        let mut set = |i: usize, sig: f64| p[(i, i)] = sig * sig;
        set(idx::MIS_X, s.phi);
        set(idx::MIS_Z, s.phi);
        set(idx::DK, s.dk);
        for i in idx::L_BG {
            set(i, s.lever);
        }
        if cfg.meas.model == LdvModelKind::CarrierCentre {
            set(idx::L_MG_X, s.lever);
            set(idx::L_MG_Z, s.lever);
            if cfg.meas.slip_state {
                set(idx::SLIP, s.slip);
            }
            if cfg.meas.pitch_state {
                set(idx::PITCH_C, s.pitch_c);
            }
            if cfg.meas.car_states {
                set(idx::SLIP_MID, s.slip_lagged);
                set(idx::SLIP_SLOW, s.slip_lagged);
                for i in idx::SLIP_DIST {
                    set(i, s.slip_dist);
                }
                set(idx::ROLL_AXIS, s.roll_axis);
                set(idx::PITCH_CTR, s.pitch_centre);
                set(idx::PITCH_MID, s.pitch_lagged);
                set(idx::PITCH_SLOW, s.pitch_lagged);
                set(idx::ROLL_GAIN, s.roll_gain);
                set(idx::ROLL_AXIS_Y, s.roll_axis_right);
                set(idx::PITCH_DEPTH, s.pitch_centre_below);
            }
        }
        if cfg.timing.estimate {
            set(idx::DELAY, cfg.timing.delay_sigma_s);
            set(idx::CLOCK_RATE, cfg.timing.rate_sigma);
        }
        if cfg.imu.estimate {
            for (i, sig) in idx::IMU_SF.zip(cfg.imu.sigmas()) {
                set(i, sig);
            }
        }
        if let Some(c) = &cfg.prior_cov {
            p.fixed_view_mut::<{ idx::N_CAL }, { idx::N_CAL }>(idx::CAL.start, idx::CAL.start)
                .copy_from(c);
            // A saved covariance is as reported ([`LdvFilter::cov8`]): dk's
            // includes the considered forward accelerometer scale (L.23),
            // which the state itself does not carry.
            let v = &mut p[(idx::DK, idx::DK)];
            *v = (*v - cfg.imu.dk_consider_var()).max(1e-14);
        }
        let car = cfg.meas.model == LdvModelKind::CarrierCentre && cfg.meas.car_states;
        if car && cfg.meas.slip_state && cfg.prior_sigma.slip_prior == SlipPrior::Tied {
            // (L.3d): the five slip gains' prior from one physical lag.
            let c = crate::slip_prior::prior(cfg.prior_sigma.slip);
            for (a, &i) in idx::SLIP_GAINS.iter().enumerate() {
                for (b, &j) in idx::SLIP_GAINS.iter().enumerate() {
                    p[(i, j)] = c[(a, b)];
                }
            }
        }
        let per_update = f64::from(cfg.readings_per_update.max(1));
        let mut kf = Kf::new(p);
        // (L.3e): the roll axis's depth is not estimated; its prior's
        // variance goes into the others' (K.2s).
        kf.consider[idx::ROLL_AXIS] = car && cfg.roll_axis_consider;
        // (L.3f): nor the pitch centre's depth, seen only as part of what
        // separates `l_bg_z` from the roll axis.
        kf.consider[idx::PITCH_DEPTH] = car;
        if cfg.imu.estimate {
            for (i, c) in idx::IMU_SF.zip(cfg.imu.consider) {
                kf.consider[i] = c;
            }
        }
        Self {
            kf,
            cal: cfg.prior,
            cfg,
            counters: LdvCounters::default(),
            qc_diag: error_model::q_continuous(&cfg.noise).diagonal(),
            n_active: if cfg.beyond_paper() {
                idx::N
            } else {
                idx::SLIP
            },
            pending: None,
            work: PropWork::default(),
            // (L.15b) the rows' configured sigmas are per reading; an update
            // of n readings has 1/n of their variance (the same noise density).
            noise: RowNoise::new(
                cfg.row_noise,
                [
                    cfg.nhc_sigma_lat_mps,
                    cfg.ldv_sigma_floor_mps,
                    cfg.nhc_sigma_up_mps,
                ]
                .map(|s| s / per_update.sqrt()),
            ),
            whiten: Whitener::new(cfg.row_noise.whiten),
            clock: ClockEstimate {
                delay_s: cfg.timing.delay_prior_s(),
                rate: 0.0,
                t_ref_s: 0.0,
            },
            gate: GateWatch::new(crate::gate_watch::BLOCK / cfg.readings_per_update.max(1)),
            imu: ImuScale::default(),
            coupling: Coupling::zeros(),
        }
    }

    /// Add one epoch's coupling of the IMU states, eq. (L.22), before its
    /// [`LdvFilter::propagate`]; applied with the propagation of the epoch.
    pub fn couple(&mut self, b: &Coupling) {
        self.coupling += b;
    }

    /// `P <- (I + B) P (I + B)^T` with the accumulated coupling `B`, eq.
    /// (L.22) ([`propagate::couple`]); after the epochs' `Phi` (their order
    /// only matters at second order in dt).
    fn apply_coupling(&mut self) {
        if !self.cfg.imu.estimate {
            return;
        }
        propagate::couple(&mut self.kf.p, &self.coupling, &mut self.work);
        self.coupling = Coupling::zeros();
    }

    /// Covariance propagation over one IMU epoch with `g` from
    /// [`crate::error_model::transition`]. Epochs are propagated together,
    /// eq. (L.11p): they wait (`pending`, their transitions composed) until
    /// [`MAX_EPOCHS_AT_ONCE`] are in or until P is needed (an update,
    /// [`LdvFilter::flush`]), and are then propagated as one interval by
    /// (L.11''). P equals the epoch-by-epoch propagation to the trapezoid's
    /// O(T^3) (tested). The calibration block, and so every calibration
    /// sigma, is not touched by propagation.
    pub fn propagate(&mut self, g: &Gdyn, dt: f64) {
        let (acc, t, k) = match self.pending.take() {
            None => (*g, dt, 1),
            Some((mut acc, t, k)) => {
                propagate::compose(&mut acc, g);
                (acc, t + dt, k + 1)
            }
        };
        self.pending = Some((acc, t, k));
        if k >= MAX_EPOCHS_AT_ONCE {
            self.complete_propagation();
        }
    }

    /// Propagate the waiting epochs now, eq. (L.11p) with (L.11'').
    fn complete_propagation(&mut self) {
        if let Some((g, dt, _)) = self.pending.take() {
            propagate::propagate(
                &mut self.kf.p,
                &g,
                &self.qc_diag,
                dt,
                self.n_active,
                &mut self.work,
            );
            self.apply_coupling();
        }
    }

    /// Reference propagation with the dense `Phi` and `Qd` of
    /// [`crate::error_model::discretise`], eq. (L.11) (completes a waiting epoch first).
    pub fn propagate_dense(&mut self, phi: &Mat15, qd: &Mat15) {
        self.complete_propagation();
        propagate::propagate_dense(&mut self.kf.p, phi, qd);
    }

    /// Gated Joseph-form update (L.12)-(L.13) from `readings` LDV readings
    /// (their mean, (L.15b)). Returns the error estimate to feed back, the
    /// outcome and the innovation covariance `S` (n axes; None when singular).
    pub fn update(
        &mut self,
        z: &Vec3,
        h: &HMat,
        r: &Mat3,
        readings: u64,
    ) -> (Option<XVec>, LdvOutcome, Option<Mat3>) {
        self.complete_propagation();
        match self.gated(z, h, r, self.cfg.gate_nis) {
            Gated::Updated(out) => {
                self.counters.updates += readings;
                self.gate.push(false);
                self.apply_cal(&out.dx);
                (
                    Some(out.dx),
                    LdvOutcome::Updated { nis: out.nis },
                    Some(out.s),
                )
            }
            Gated::Rejected { nis, s } => {
                self.counters.rejected += readings;
                if self.gate.push(true) {
                    self.recover_from_lockout();
                }
                (None, LdvOutcome::Gated { nis }, Some(s))
            }
            Gated::Singular => (None, LdvOutcome::Gated { nis: f64::INFINITY }, None),
        }
    }

    /// Whether the NHC rows are prewhitened (L.10h).
    pub fn whitening(&self) -> bool {
        self.cfg.row_noise.enabled && self.cfg.row_noise.whiten.any()
    }

    /// Diagonal of `H P H^T` for rows `h`, the waiting epochs propagated
    /// first (as an update does).
    pub(crate) fn hph_diag(&mut self, h: &HMat) -> [f64; 3] {
        self.complete_propagation();
        let u = self.kf.p * h.transpose();
        std::array::from_fn(|i| h.row(i).dot(&u.column(i).transpose()))
    }

    /// Zero-velocity update: `z = v_n` (the velocity error, less the LDV's
    /// reading at rest, (L.15a)), `H = [0 I 0 ...]`, noise `sigma_mps`.
    pub fn zupt(&mut self, v_n: &Vec3, sigma_mps: f64) -> Option<XVec> {
        self.complete_propagation();
        self.whiten.restart();
        let mut h = HMat::zeros();
        h.fixed_view_mut::<3, 3>(0, at(idx::VEL))
            .copy_from(&Mat3::identity());
        let r = Mat3::identity() * sigma_mps.powi(2);
        let Gated::Updated(out) = self.gated(v_n, &h, &r, f64::INFINITY) else {
            return None;
        };
        self.counters.zupts += 1;
        self.apply_cal(&out.dx);
        Some(out.dx)
    }

    /// The gated Joseph update over the states in use.
    fn gated(&mut self, z: &Vec3, h: &HMat, r: &Mat3, gate: f64) -> Gated<{ idx::N }> {
        if self.n_active == idx::SLIP {
            self.kf
                .update_gated_leading::<3, { idx::SLIP }>(z, h, r, gate)
        } else {
            self.kf.update_gated(z, h, r, gate)
        }
    }

    /// Closed-loop feedback of the calibration part, eq. (L.14): `theta <- theta + dtheta`.
    fn apply_cal(&mut self, dx: &XVec) {
        let c = &mut self.cal;
        c.phi_x += dx[idx::MIS_X];
        c.phi_z += dx[idx::MIS_Z];
        c.dk += dx[idx::DK];
        c.l_bg_m += dx.fixed_rows::<3>(at(idx::L_BG));
        c.l_mg_x += dx[idx::L_MG_X];
        c.l_mg_z += dx[idx::L_MG_Z];
        c.slip += dx[idx::SLIP];
        c.pitch_c += dx[idx::PITCH_C];
        c.slip_mid += dx[idx::SLIP_MID];
        c.slip_slow += dx[idx::SLIP_SLOW];
        c.roll_axis += dx[idx::ROLL_AXIS];
        c.pitch_centre += dx[idx::PITCH_CTR];
        c.pitch_mid += dx[idx::PITCH_MID];
        c.pitch_slow += dx[idx::PITCH_SLOW];
        c.roll_gain += dx[idx::ROLL_GAIN];
        c.roll_axis_right += dx[idx::ROLL_AXIS_Y];
        c.pitch_centre_below += dx[idx::PITCH_DEPTH];
        for (k, i) in idx::SLIP_DIST.enumerate() {
            c.slip_dist[k] += dx[i];
        }
        self.clock.delay_s += dx[idx::DELAY];
        self.clock.rate += dx[idx::CLOCK_RATE];
        for (k, i) in idx::IMU_SF.enumerate() {
            self.imu.x[k] += dx[i];
        }
    }

    /// Recovery from a gate lock-out, eq. (L.20): the states that a cascade
    /// drives wrong with a collapsed sigma (scale factor, delay, clock rate,
    /// and the velocity) get their prior variance back, so that the next
    /// readings pass the gate and pull them back.
    fn recover_from_lockout(&mut self) {
        self.counters.lockouts += 1;
        self.whiten.restart();
        let p = &mut self.kf.p;
        let add = |p: &mut PMat, i: usize, sig: f64| p[(i, i)] += sig * sig;
        // dk: its prior, or twice the scale the block's residuals ask for.
        add(
            p,
            idx::DK,
            self.cfg
                .prior_sigma
                .dk
                .max(2.0 * self.gate.last_rel_residual),
        );
        for i in idx::VEL {
            add(p, i, crate::gate_watch::RECOVERY_VEL_SIGMA_MPS);
        }
        if self.cfg.timing.estimate {
            add(p, idx::DELAY, self.cfg.timing.delay_sigma_s);
            add(p, idx::CLOCK_RATE, self.cfg.timing.rate_sigma);
        }
    }

    /// Propagate the epochs that wait now, eq. (L.11p), so that
    /// [`LdvFilter::covariance`] is at the latest epoch. This is a choice
    /// of the caller: later results equal those without it only to rounding.
    pub fn flush(&mut self) {
        self.complete_propagation();
    }
}

#[path = "ldv_filter_read.rs"]
mod read;
