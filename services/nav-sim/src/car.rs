//! A family of realistic cars: how a real car's body and rear axle depart
//! from the NHC at the carrier centre, `docs/simulator.md` (T.11)-(T.16).
//!
//! Lagged rear-axle slip, body roll about a roll axis below O_g and pitch
//! about a pitch centre off O_g with second-order suspension dynamics, road
//! camber about the ground line, heave and lateral road noise. The lagged
//! and noisy parts are integrated once per drive onto the IMU grid
//! ([`Response`], `car_response.rs`) and read back by quintic Hermite interpolation, so every
//! channel is C2 in time and the rigid-body truth of [`crate::truth`] stays
//! exact for whatever motion the table defines.
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

pub use crate::car_response::{Jet, Response, CAMBER, HEAVE, LATERAL, N_CH, PITCH, ROLL, SLIP};

/// Departures of a real car from the NHC at O_g (all zero = the ideal car).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct VehicleDynamics {
    /// Rear-axle slip angle per lateral acceleration, rad per m/s^2: lateral
    /// velocity at O_g = v * beta, outward in a turn (T.11).
    pub slip_rad_per_mps2: f64,
    /// First-order lag of the slip angle behind `k a_lat`, s (0 = none;
    /// unused when `slip_relax_m` is set).
    pub slip_lag_s: f64,
    /// Relaxation length of the slip, m (T.12a): when non-zero the lag is
    /// `slip_relax_m / v` instead of `slip_lag_s`, shorter the faster the car
    /// (a tyre's lateral force builds up over a distance rolled, not a time).
    pub slip_relax_m: f64,
    /// Body pitch against the road per forward acceleration, rad per m/s^2
    /// (nose up when accelerating).
    pub pitch_rad_per_mps2: f64,
    /// Pitch mode natural frequency, Hz (0 = the pitch follows `a_fwd` at once).
    pub pitch_freq_hz: f64,
    /// Pitch mode damping ratio.
    pub pitch_damping: f64,
    /// Pitch centre ahead of O_g, m.
    pub pitch_centre_fwd_m: f64,
    /// Pitch centre below O_g, m.
    pub pitch_centre_below_m: f64,
    /// Body roll per lateral acceleration, rad per m/s^2 (outward).
    pub roll_rad_per_mps2: f64,
    /// Roll mode natural frequency, Hz (0 = the roll follows `a_lat` at once).
    pub roll_freq_hz: f64,
    /// Roll mode damping ratio.
    pub roll_damping: f64,
    /// Roll axis below O_g, m.
    pub roll_axis_below_m: f64,
    /// Roll axis to the right of O_g, m (suspension asymmetry, load).
    pub roll_axis_right_m: f64,
    /// Deterministic heave (one sine) amplitude while moving, m.
    pub heave_amp_m: f64,
    /// Its frequency, Hz.
    pub heave_freq_hz: f64,
    /// Road roughness and camber (random, speed-dependent).
    pub road: RoadNoise,
}

/// Road-induced motion, each a sum of sines with random frequencies in its
/// band and random phases, faded in with speed by `v / (v + 5 m/s)` (T.14).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RoadNoise {
    /// Vertical velocity of O_g from heave (rms, m/s), band 1-2 Hz.
    pub heave_rms_mps: f64,
    /// Lateral velocity of O_g from tyre compliance (rms, m/s), band 0.5-3 Hz.
    pub lateral_rms_mps: f64,
    /// Body roll from the road about the roll axis (rms, rad), band 1-2 Hz.
    pub roll_rms_rad: f64,
    /// Body pitch from the road about the pitch centre (rms, rad), band 1-2 Hz.
    pub pitch_rms_rad: f64,
    /// Road camber changes (rms, rad), band 0.03-0.3 Hz, about the ground line.
    pub camber_rms_rad: f64,
    /// Ground line below O_g, m.
    pub ground_below_m: f64,
    /// Seed of the sines.
    pub seed: u64,
}

/// Uniform draw in `[lo, hi]`.
pub(crate) fn uni(rng: &mut ChaCha8Rng, lo: f64, hi: f64) -> f64 {
    lo + (hi - lo) * rng.gen::<f64>()
}

impl VehicleDynamics {
    /// Whether this car obeys the NHC at O_g exactly.
    pub fn is_ideal(&self) -> bool {
        *self == Self::default()
    }

    /// Whether the slip angle lags `k a_lat` (T.12), (T.12a).
    pub fn slip_lagged(&self) -> bool {
        self.slip_relax_m > 0.0 || self.slip_lag_s > 0.0
    }

    /// The slip lag's inverse `1/tau` at speed `v_mps` and its time
    /// derivative at forward acceleration `a_mps2`, 1/s and 1/s^2, (T.12a):
    /// `slip_relax_m > 0`: `v_e / L` with `v_e = sqrt(v^2 + V0^2)`, `V0` 1 m/s
    /// (smooth at rest, where the car does not turn); otherwise
    /// `1 / slip_lag_s`, constant.
    pub fn slip_rate(&self, v_mps: f64, a_mps2: f64) -> (f64, f64) {
        const V0_MPS: f64 = 1.0;
        if self.slip_relax_m > 0.0 {
            let ve = (v_mps * v_mps + V0_MPS * V0_MPS).sqrt();
            (
                ve / self.slip_relax_m,
                v_mps * a_mps2 / (ve * self.slip_relax_m),
            )
        } else {
            (1.0 / self.slip_lag_s.max(1e-9), 0.0)
        }
    }

    /// A realistic passenger car, every parameter drawn per seed from the
    /// ranges of `docs/simulator.md` ("The family of cars").
    pub fn realistic(seed: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x4341_5253);
        let deg = |x: f64| x.to_radians();
        Self {
            slip_rad_per_mps2: deg(uni(&mut r, 0.1, 0.5)),
            slip_lag_s: uni(&mut r, 0.05, 0.5),
            pitch_rad_per_mps2: deg(uni(&mut r, 0.1, 0.4)),
            pitch_freq_hz: uni(&mut r, 1.0, 2.0),
            pitch_damping: uni(&mut r, 0.3, 0.6),
            pitch_centre_fwd_m: uni(&mut r, 0.3, 2.0),
            pitch_centre_below_m: uni(&mut r, 0.0, 0.4),
            roll_rad_per_mps2: deg(uni(&mut r, 0.3, 0.8)),
            roll_freq_hz: uni(&mut r, 1.0, 2.0),
            roll_damping: uni(&mut r, 0.3, 0.6),
            roll_axis_below_m: uni(&mut r, 0.1, 0.5),
            roll_axis_right_m: uni(&mut r, -0.052, 0.052),
            heave_amp_m: 0.0,
            heave_freq_hz: 0.0,
            road: RoadNoise {
                heave_rms_mps: uni(&mut r, 0.005, 0.02),
                lateral_rms_mps: uni(&mut r, 0.002, 0.01),
                roll_rms_rad: deg(uni(&mut r, 0.02, 0.1)),
                pitch_rms_rad: deg(uni(&mut r, 0.02, 0.1)),
                camber_rms_rad: deg(uni(&mut r, 0.1, 0.5)),
                ground_below_m: uni(&mut r, 0.25, 0.4),
                seed: r.gen(),
            },
            slip_relax_m: 0.0,
        }
    }

    /// [`Self::realistic`] whose slip lags over a distance rolled (T.12a),
    /// its relaxation length drawn per seed; every other parameter is the
    /// fixed-lag car's of the same seed.
    pub fn relaxing(seed: u64) -> Self {
        let mut r = ChaCha8Rng::seed_from_u64(seed ^ 0x5245_4c58);
        Self {
            slip_relax_m: uni(&mut r, 0.3, 1.5),
            ..Self::realistic(seed)
        }
    }

    /// The parameters as (name, value in the unit its name gives) pairs, for
    /// truth files and reports.
    pub fn describe(&self) -> Vec<(&'static str, f64)> {
        let d = |x: f64| x.to_degrees();
        vec![
            ("slip_deg_per_mps2", d(self.slip_rad_per_mps2)),
            ("slip_lag_s", self.slip_lag_s),
            ("slip_relax_m", self.slip_relax_m),
            ("pitch_deg_per_mps2", d(self.pitch_rad_per_mps2)),
            ("pitch_freq_hz", self.pitch_freq_hz),
            ("pitch_damping", self.pitch_damping),
            ("pitch_centre_fwd_m", self.pitch_centre_fwd_m),
            ("pitch_centre_below_m", self.pitch_centre_below_m),
            ("roll_deg_per_mps2", d(self.roll_rad_per_mps2)),
            ("roll_freq_hz", self.roll_freq_hz),
            ("roll_damping", self.roll_damping),
            ("roll_axis_below_m", self.roll_axis_below_m),
            ("roll_axis_right_m", self.roll_axis_right_m),
            ("heave_amp_m", self.heave_amp_m),
            ("heave_freq_hz", self.heave_freq_hz),
            ("road_heave_rms_mps", self.road.heave_rms_mps),
            ("road_lateral_rms_mps", self.road.lateral_rms_mps),
            ("road_roll_rms_deg", d(self.road.roll_rms_rad)),
            ("road_pitch_rms_deg", d(self.road.pitch_rms_rad)),
            ("road_camber_rms_deg", d(self.road.camber_rms_rad)),
            ("ground_below_m", self.road.ground_below_m),
        ]
    }
}
