//! Monte-Carlo over the family of cars (`docs/ldv-filter.md`, "Honesty by
//! Monte-Carlo"): per seed a town drive, a car (ideal or realistic, every
//! parameter drawn from its range), random IMU biases and noise, and a true
//! calibration drawn from the filter's prior, run through the navigator and
//! judged against the truth with the rules of the test tier.
pub use crate::family_verdict::{table, verdict, verdict_with, Verdict};
use crate::{drives, simulate, Effects, ImuErrors, SensorRealism, SimConfig, VehicleDynamics};
use nav_core::calib::{CalibrationSigma, LdvCalibration, ROLL_AXIS_PRIOR};
use nav_core::ldv_filter::LdvFilterConfig;
use nav_core::navigator::NavigatorState;
use rand::SeedableRng;
use rand_distr::{Distribution, StandardNormal};

/// Names of the judged quantities: the 8 calibration states, then
/// `l_mg_x - l_bg_x` (what the forward row sees in yaw).
pub const NAMES: [&str; 9] = [
    "phi_x",
    "phi_z",
    "dk",
    "l_bg_x",
    "l_bg_y",
    "l_bg_z",
    "l_mg_x",
    "l_mg_z",
    "l_mg_x-l_bg_x",
];
/// The strongly observed quantities, bounded on every run.
pub const STRONG: [usize; 5] = [0, 1, 2, 4, 8];
/// Tight bounds of the strong ones (rad, rad, 1, m, m) by index of [`NAMES`].
pub fn tight_bound(i: usize) -> f64 {
    match i {
        0 | 1 => 0.005f64.to_radians(),
        2 => 3e-5,
        _ => 0.005,
    }
}

/// The prior the truth is drawn from (around the paper's values).
pub fn mc_prior_sigma() -> CalibrationSigma {
    CalibrationSigma {
        phi: 0.5f64.to_radians(),
        dk: 1e-3,
        lever: 0.1,
        ..CalibrationSigma::default()
    }
}

/// Which car.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Car {
    /// The NHC holds exactly at O_g (roll in turns about O_g).
    Ideal,
    /// [`VehicleDynamics::realistic`].
    Realistic,
    /// [`VehicleDynamics::relaxing`]: a realistic car whose slip lags over
    /// a distance rolled (T.12a).
    Relaxing,
}

/// One run's outcome.
#[derive(Debug, Clone)]
pub struct RunResult {
    /// Seed.
    pub seed: u64,
    /// Car.
    pub car: Car,
    /// Error (estimate - truth) of each quantity of [`NAMES`].
    pub err: [f64; 9],
    /// Its 1 sigma.
    pub sigma: [f64; 9],
    /// Reported converged (never for the combination).
    pub converged: [bool; 9],
    /// LDV/NHC updates.
    pub updates: u64,
    /// Gated.
    pub gated: u64,
    /// ZUPTs.
    pub zupts: u64,
    /// Error of the estimated delay (at the start of navigation, s) and of
    /// the clock rate (s/s), (L.17).
    pub time_err: [f64; 2],
    /// Their 1 sigma (0 when not estimated).
    pub time_sigma: [f64; 2],
    /// True scale-factor error of the forward accelerometer (what dk
    /// cannot be told from, (L.23)).
    pub fwd_accel_scale: f64,
    /// Error of the IMU states, `idx::IMU_SF` order (L.21), and their 1
    /// sigma (0 when not estimated).
    pub imu_err: [f64; 5],
    /// See `imu_err`.
    pub imu_sigma: [f64; 5],
    /// The final navigator state.
    pub state: NavigatorState,
    /// Drive length, m.
    pub distance_m: f64,
}

/// The simulation of run `seed` with the true calibration drawn from
/// [`mc_prior_sigma`] around the paper's values.
pub fn sim_config(seed: u64, car: Car) -> SimConfig {
    let mut cfg = SimConfig::paper(seed);
    cfg.imu = ImuErrors::navigation_grade_random(seed);
    let sig = mc_prior_sigma();
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x5452_5554);
    let mut g = || -> f64 { StandardNormal.sample(&mut rng) };
    cfg.ldv.phi_x += sig.phi * g();
    cfg.ldv.phi_z += sig.phi * g();
    cfg.ldv.dk += sig.dk * g();
    for i in 0..3 {
        cfg.l_bg_m[i] += sig.lever * g();
    }
    cfg.l_mg_m[0] += sig.lever * g();
    cfg.l_mg_m[2] += sig.lever * g();
    match car {
        Car::Realistic => cfg.dynamics = VehicleDynamics::realistic(seed),
        Car::Relaxing => cfg.dynamics = VehicleDynamics::relaxing(seed),
        Car::Ideal => {}
    }
    cfg
}

/// [`sim_config`] with the real-sensor effects `on` drawn for this seed
/// (the sways inside the first `static_s` seconds).
pub fn sim_config_sensors(seed: u64, car: Car, on: Effects, static_s: f64) -> SimConfig {
    let mut cfg = sim_config(seed, car);
    cfg.realism = SensorRealism::draw(seed, on, static_s);
    if on.ldv_faults {
        cfg.ldv_faults = SensorRealism::draw_ldv_faults(seed, static_s);
    }
    cfg
}

/// The filter's prior for these runs: mean the paper's values, sigma
/// [`mc_prior_sigma`], on top of `base` (the model under test).
pub fn with_mc_prior(mut base: LdvFilterConfig) -> LdvFilterConfig {
    let n = SimConfig::paper(0);
    let (roll_axis, roll_gain, pitch_centre_below) = (
        base.prior.roll_axis,
        base.prior.roll_gain,
        base.prior.pitch_centre_below,
    );
    base.prior = LdvCalibration {
        phi_x: n.ldv.phi_x,
        phi_z: n.ldv.phi_z,
        dk: n.ldv.dk,
        l_bg_m: n.l_bg_m,
        l_mg_x: n.l_mg_m[0],
        l_mg_z: n.l_mg_m[2],
        roll_axis,
        roll_gain,
        pitch_centre_below,
        ..LdvCalibration::default()
    };
    let car = base.prior_sigma;
    base.prior_sigma = CalibrationSigma {
        roll_axis: if base.meas.car_states {
            ROLL_AXIS_PRIOR.1
        } else {
            car.roll_axis
        },
        roll_gain: car.roll_gain,
        roll_axis_right: car.roll_axis_right,
        pitch_centre_below: car.pitch_centre_below,
        slip: car.slip,
        slip_lagged: car.slip_lagged,
        slip_dist: car.slip_dist,
        slip_prior: car.slip_prior,
        ..mc_prior_sigma()
    };
    base
}

/// Length of a run: static alignment and town driving, s.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RunLength {
    /// Static alignment, s.
    pub static_s: f64,
    /// Town driving, s (about).
    pub moving_s: f64,
}

impl RunLength {
    /// The paper's: 15 min static, 25 min of driving.
    pub const PAPER: Self = Self {
        static_s: 900.0,
        moving_s: 1500.0,
    };
    /// The test tier's: 5 min static, 15 min of driving.
    pub const TIER: Self = Self {
        static_s: 300.0,
        moving_s: 900.0,
    };
}

/// Run seed `seed` of `car` through a navigator with `ldv` (its prior
/// replaced by [`with_mc_prior`]) on a town drive of `len`.
pub fn run(seed: u64, car: Car, ldv: LdvFilterConfig, len: RunLength) -> RunResult {
    run_sensors(seed, car, family_sensors(car), ldv, len)
}

/// The sensors of the family's cars. A realistic car carries a real IMU:
/// scale factors and non-orthogonality drawn per seed from the data-sheet
/// ranges of (T.19) (no bias drift: its biases are random constants), so
/// that dk's sigma, which includes the forward accelerometer's data-sheet
/// scale factor (L.23), is checked against IMUs that have one. The ideal
/// car keeps a perfect-scale IMU: the clean reference of the paper's
/// comparison.
pub fn family_sensors(car: Car) -> Effects {
    match car {
        Car::Realistic | Car::Relaxing => Effects {
            imu_errors: true,
            ..Effects::NONE
        },
        Car::Ideal => Effects::NONE,
    }
}

/// [`run`] with the real-sensor effects `on` (issue 15).
pub fn run_sensors(
    seed: u64,
    car: Car,
    on: Effects,
    ldv: LdvFilterConfig,
    len: RunLength,
) -> RunResult {
    run_traced(seed, car, on, ldv, len, |_, _| {})
}

/// [`run_sensors`] calling `each` after every IMU epoch (index, navigator).
pub fn run_traced(
    seed: u64,
    car: Car,
    on: Effects,
    ldv: LdvFilterConfig,
    len: RunLength,
    each: impl FnMut(usize, &mut nav_core::navigator::Navigator),
) -> RunResult {
    let cfg = sim_config_sensors(seed, car, on, len.static_s);
    run_config_traced(seed, car, &cfg, ldv, len, each)
}

/// [`run_traced`] on a given simulation `cfg` (e.g. [`sim_config_sensors`]
/// with a clock rate or latency set by hand).
pub fn run_config_traced(
    seed: u64,
    car: Car,
    cfg: &SimConfig,
    ldv: LdvFilterConfig,
    len: RunLength,
    each: impl FnMut(usize, &mut nav_core::navigator::Navigator),
) -> RunResult {
    let roll = if car == Car::Ideal {
        0.4f64.to_radians()
    } else {
        0.0
    };
    let prof = drives::town_drive(seed, len.static_s, len.moving_s, roll);
    let rec = simulate(&prof, cfg);
    let mut ins = nav_core::InsConfig::new(rec.config.start);
    ins.static_s = len.static_s;
    ins.coarse_s = nav_core::settings::coarse_s_for(len.static_s);
    let mut nav = nav_core::navigator::Navigator::new(nav_core::navigator::NavigatorConfig {
        ins,
        ldv: with_mc_prior(ldv),
    })
    .expect("valid configuration");
    crate::replay::replay(&rec, &mut nav, each);
    let st = nav.state();
    judge_state(seed, car, cfg, st, rec.distance_m())
}

/// Errors and sigmas of a final state against the truth of `cfg`.
pub fn judge_state(
    seed: u64,
    car: Car,
    cfg: &SimConfig,
    st: NavigatorState,
    distance_m: f64,
) -> RunResult {
    let t = cfg.true_calibration();
    let e = st.cal.as_array();
    let mut err = [0.0; 9];
    let mut sigma = [0.0; 9];
    let mut converged = [false; 9];
    for i in 0..8 {
        err[i] = e[i] - t[i];
        sigma[i] = st.cal_sigma[i];
        converged[i] = st.converged[i];
    }
    err[8] = (e[6] - e[3]) - (t[6] - t[3]);
    let ck = &st.clock;
    let time_err = [
        ck.delay_s - cfg.realism.true_delay(ck.t_ref_s),
        ck.rate
            - (cfg.realism.true_delay(ck.t_ref_s + 1000.0) - cfg.realism.true_delay(ck.t_ref_s))
                / 1000.0,
    ];
    let c = &st.cal_cov;
    sigma[8] = (c[(6, 6)] + c[(3, 3)] - 2.0 * c[(3, 6)]).max(0.0).sqrt();
    // measured = (I + E) true: the states are E's (2,2), (0,2), (1,2) of
    // the gyros and (0,0), (0,1) of the accelerometers.
    let (g, a) = (cfg.realism.gyro_matrix, cfg.realism.accel_matrix);
    let imu_true = [
        g[(2, 2)] - 1.0,
        g[(0, 2)],
        g[(1, 2)],
        a[(0, 0)] - 1.0,
        a[(0, 1)],
    ];
    let imu_err = std::array::from_fn(|i| st.imu_scale.x[i] - imu_true[i]);
    RunResult {
        seed,
        car,
        err,
        sigma,
        converged,
        updates: st.counters.updates,
        gated: st.counters.rejected,
        zupts: st.counters.zupts,
        time_err,
        time_sigma: st.clock_sigma,
        fwd_accel_scale: cfg.realism.accel_matrix[(1, 1)] - 1.0,
        imu_err,
        imu_sigma: st.imu_scale_sigma,
        state: st,
        distance_m,
    }
}

/// `f` over `jobs` on two threads (the machine's cores), results in the
/// jobs' order.
pub fn run_parallel<J: Sync, R: Send>(jobs: &[J], f: impl Fn(&J) -> R + Sync) -> Vec<R> {
    let next = std::sync::atomic::AtomicUsize::new(0);
    let out = std::sync::Mutex::new(Vec::with_capacity(jobs.len()));
    std::thread::scope(|s| {
        for _ in 0..2 {
            s.spawn(|| loop {
                let i = next.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                let Some(job) = jobs.get(i) else { break };
                let r = f(job);
                out.lock().unwrap_or_else(|e| e.into_inner()).push((i, r));
            });
        }
    });
    let mut v = out.into_inner().unwrap_or_else(|e| e.into_inner());
    v.sort_by_key(|(i, _)| *i);
    v.into_iter().map(|(_, r)| r).collect()
}
