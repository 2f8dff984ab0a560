//! Dead reckoning as the paper evaluates it: attitude from gyro integration
//! (from the alignment attitude or a given one), velocity from the LDV
//! reading compensated with a calibration, position integrated (D.1)-(D.3).
//! The three variants differ only in the calibration the measurement model
//! is given: `Raw` none, `ScaleMisalignment` dk and phi, `Full` all of it.
use crate::calib::LdvCalibration;
use crate::earth;
use crate::ldv_meas::{measure, MeasInput, MeasOptions};
use crate::mech::{advance, attitude_step};
use crate::types::{Geodetic, ImuIncrement, NavState, Vec3};

/// Which compensation of the LDV reading.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DrVariant {
    /// The reading taken as the IMU's forward speed.
    Raw,
    /// Scale factor and misalignment only.
    ScaleMisalignment,
    /// Scale factor, misalignment and both lever arms (and slip if estimated).
    Full,
}

impl DrVariant {
    /// All variants in report order.
    pub const ALL: [DrVariant; 3] = [
        DrVariant::Raw,
        DrVariant::ScaleMisalignment,
        DrVariant::Full,
    ];

    /// Name used in files.
    pub fn name(self) -> &'static str {
        match self {
            Self::Raw => "raw",
            Self::ScaleMisalignment => "scale_misalignment",
            Self::Full => "full",
        }
    }

    /// The part of a calibration this variant applies.
    pub fn applied(self, cal: &LdvCalibration) -> LdvCalibration {
        match self {
            Self::Raw => LdvCalibration::default(),
            Self::ScaleMisalignment => LdvCalibration {
                dk: cal.dk,
                phi_x: cal.phi_x,
                phi_z: cal.phi_z,
                ..Default::default()
            },
            Self::Full => *cal,
        }
    }
}

/// One dead reckoner.
#[derive(Debug, Clone)]
pub struct DeadReckoner {
    cal: LdvCalibration,
    opt: MeasOptions,
    state: NavState,
    bias_g_b: Vec3,
    dth_prev: Option<Vec3>,
    w_eb_b: Vec3,
    speed: Option<f64>,
    v_prev_n: Vec3,
    distance_m: f64,
}

impl DeadReckoner {
    /// Start at `init` (attitude and position of O_b; its velocity is ignored)
    /// with gyro bias `bias_g_b` removed from every epoch.
    pub fn new(
        init: NavState,
        bias_g_b: Vec3,
        cal: &LdvCalibration,
        variant: DrVariant,
        opt: MeasOptions,
    ) -> Self {
        Self {
            cal: variant.applied(cal),
            opt,
            state: NavState {
                v_n: Vec3::zeros(),
                ..init
            },
            bias_g_b,
            dth_prev: None,
            w_eb_b: Vec3::zeros(),
            speed: None,
            v_prev_n: Vec3::zeros(),
            distance_m: 0.0,
        }
    }

    /// Replace the measurement options (the model the calibration belongs to).
    pub fn set_options(&mut self, opt: MeasOptions) {
        self.opt = opt;
    }

    /// Replace the calibration (an online estimate that moved), keeping the variant's part.
    pub fn set_calibration(&mut self, cal: &LdvCalibration, variant: DrVariant) {
        self.cal = variant.applied(cal);
    }

    /// Latest LDV reading (held until the next one).
    pub fn push_ldv(&mut self, speed_mps: f64) {
        if speed_mps.is_finite() {
            self.speed = Some(speed_mps);
        }
    }

    /// One IMU epoch: attitude (D.1), velocity from the held reading (D.2),
    /// position with the mean velocity of the interval (D.3).
    pub fn push_imu(&mut self, inc: &ImuIncrement) {
        let dt = inc.dt_s;
        let dth = inc.d_theta_b - self.bias_g_b * dt;
        let dth_p = self.dth_prev.unwrap_or(dth);
        let pos = self.state.pos;
        let w_ie = earth::w_ie_n(pos.lat_rad);
        let zeta = (w_ie + earth::w_en_n(&pos, &self.v_prev_n)) * dt;
        let q = attitude_step(&self.state.q_nb, &dth, &dth_p, &zeta);
        let c_nb = q.to_rotation_matrix().into_inner();
        self.w_eb_b = dth / dt - c_nb.transpose() * w_ie;
        let v_n = match self.speed {
            Some(y) => {
                let m = measure(
                    &MeasInput {
                        c_nb,
                        v_n: Vec3::zeros(),
                        w_eb_b: self.w_eb_b,
                        w_ie_n: w_ie,
                        reading_mps: y,
                        accel_fwd_mps2: 0.0,
                        accel_lat_lp_mps2: [0.0; 4],
                        accel_fwd_lp_mps2: [0.0; 2],
                        pitch_resid_rad: 0.0,
                    },
                    &self.cal,
                    &self.opt,
                );
                -m.z
            }
            None => Vec3::zeros(),
        };
        let v_avg = 0.5 * (self.v_prev_n + v_n);
        let pos1: Geodetic = advance(&pos, &v_avg, dt);
        self.distance_m += (v_avg[0].hypot(v_avg[1])) * dt;
        self.v_prev_n = v_n;
        self.dth_prev = Some(dth);
        self.state = NavState {
            t_s: inc.t_s,
            q_nb: q,
            v_n,
            pos: pos1,
        };
    }

    /// Current state.
    pub fn state(&self) -> &NavState {
        &self.state
    }

    /// Horizontal distance travelled, m.
    pub fn distance_m(&self) -> f64 {
        self.distance_m
    }
}

/// Horizontal-error statistics of a track against a reference.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct DrMetrics {
    sum_sq: f64,
    n: u64,
    /// Largest horizontal error, m.
    pub max_m: f64,
    /// Last horizontal error, m.
    pub final_m: f64,
}

impl DrMetrics {
    /// Add one comparison.
    pub fn push(&mut self, err_m: f64) {
        self.sum_sq += err_m * err_m;
        self.n += 1;
        self.max_m = self.max_m.max(err_m);
        self.final_m = err_m;
    }

    /// RMS horizontal error, m.
    pub fn rms_m(&self) -> f64 {
        if self.n == 0 {
            f64::NAN
        } else {
            (self.sum_sq / self.n as f64).sqrt()
        }
    }

    /// Number of comparisons.
    pub fn count(&self) -> u64 {
        self.n
    }
}
