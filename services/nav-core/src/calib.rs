//! The LDV calibration parameters and their options (values, not filter code).
use crate::types::Vec3;

/// Which velocity model relates the LDV reading to the SINS.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LdvModelKind {
    /// The paper's carrier-centre model: NHC at O_g, lever arms O_g->O_b (3-D)
    /// and O_g->O_m (right, up), eq. (L.1)-(L.3a).
    CarrierCentre,
    /// The traditional model (paper ref. [13]): the 1-D reading taken as the
    /// full velocity of O_m, one 3-D lever arm O_b->O_m, eq. (L.9).
    Traditional,
}

impl LdvModelKind {
    /// Name used in files.
    pub fn name(self) -> &'static str {
        match self {
            Self::CarrierCentre => "carrier-centre",
            Self::Traditional => "traditional",
        }
    }
}

/// Estimated (or true) LDV calibration.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LdvCalibration {
    /// Scale-factor error: reading = (1 + dk) * true forward speed of O_m.
    pub dk: f64,
    /// Pitch misalignment of m relative to b, rad.
    pub phi_x: f64,
    /// Heading misalignment of m relative to b, rad.
    pub phi_z: f64,
    /// O_g -> O_b in m axes, m (traditional model: O_b -> O_m).
    pub l_bg_m: Vec3,
    /// O_g -> O_m right component, m.
    pub l_mg_x: f64,
    /// O_g -> O_m up component, m.
    pub l_mg_z: f64,
    /// Slip angle per lateral acceleration, rad per m/s^2.
    pub slip: f64,
    /// Body pitch against the road per forward acceleration, rad per m/s^2.
    pub pitch_c: f64,
    /// Slip gain through the first low-pass of
    /// [`crate::ldv_meas::SLIP_BASIS_S`], rad per m/s^2 (L.3a).
    pub slip_mid: f64,
    /// Slip gain through the second low-pass of
    /// [`crate::ldv_meas::SLIP_BASIS_S`], rad per m/s^2 (L.3a).
    pub slip_slow: f64,
    /// Pitch gain through the 0.05 s low-pass, rad per m/s^2 (L.3a).
    pub pitch_mid: f64,
    /// Pitch gain through the 0.2 s low-pass, rad per m/s^2 (L.3a).
    pub pitch_slow: f64,
    /// Roll axis below O_g, m (L.3a).
    pub roll_axis: f64,
    /// Pitch centre ahead of O_g, m (L.3a).
    pub pitch_centre: f64,
    /// Body roll per lateral acceleration, rad per m/s^2 (L.3a).
    pub roll_gain: f64,
    /// Roll axis to the right of O_g, m (L.3a).
    pub roll_axis_right: f64,
    /// Slip gains through the low-passes over the distances
    /// [`crate::ldv_meas::SLIP_RELAX_M`] rolled, rad per m/s^2 (L.3a).
    pub slip_dist: [f64; 2],
    /// Pitch centre below O_g, m (L.3f).
    pub pitch_centre_below: f64,
}

impl LdvCalibration {
    /// The car states in [`crate::idx::CAR`] order: slip, pitch compliance,
    /// slip mid, roll axis, pitch centre, pitch mid, slip slow, pitch slow,
    /// roll gain, roll axis right, the two slips over distance, pitch centre
    /// depth.
    pub fn car_array(&self) -> [f64; crate::idx::N_CAR] {
        [
            self.slip,
            self.pitch_c,
            self.slip_mid,
            self.roll_axis,
            self.pitch_centre,
            self.pitch_mid,
            self.slip_slow,
            self.pitch_slow,
            self.roll_gain,
            self.roll_axis_right,
            self.slip_dist[0],
            self.slip_dist[1],
            self.pitch_centre_below,
        ]
    }

    /// Steady-state slip angle per lateral acceleration (all four slip
    /// gains), rad per m/s^2.
    pub fn slip_total(&self) -> f64 {
        self.slip + self.slip_mid + self.slip_slow + self.slip_dist[0] + self.slip_dist[1]
    }

    /// The 8 paper parameters in state order `[phi_x, phi_z, dk, l_bg(3), l_mg_x, l_mg_z]`.
    pub fn as_array(&self) -> [f64; 8] {
        [
            self.phi_x,
            self.phi_z,
            self.dk,
            self.l_bg_m[0],
            self.l_bg_m[1],
            self.l_bg_m[2],
            self.l_mg_x,
            self.l_mg_z,
        ]
    }

    /// All finite.
    pub fn is_finite(&self) -> bool {
        self.as_array().iter().all(|x| x.is_finite())
            && self.car_array().iter().all(|x| x.is_finite())
    }
}

/// Prior of the roll-axis depth below O_g (mean, 1 sigma), m: passenger
/// cars put it 0.0-0.5 m below the rear-axle centre (docs/ldv-filter.md,
/// "The car states"). It is only seen together with `l_bg_z`, so this prior
/// is what the vertical lever arms' sigma honestly rests on.
pub const ROLL_AXIS_PRIOR: (f64, f64) = (0.25, 0.15);

/// Prior sigma of the roll axis's offset to the right of O_g, m (mean 0):
/// suspension asymmetry and load move a real car's roll axis sideways by a
/// few centimetres; the vertical row sees it exactly as it sees `l_bg_x`.
pub const ROLL_AXIS_RIGHT_SIGMA: f64 = 0.03;

/// Prior of the pitch centre's depth below O_g (mean, 1 sigma), m: the
/// centre of the body's pitch lies near the ground, 0.0-0.4 m below the
/// rear-axle centre on the family's cars (docs/ldv-filter.md (L.3f)). It is
/// seen only through the pitch times the yaw rate, as the part of `l_bg_z`
/// that (L.3c) separates from the roll axis, so it is a consider state.
pub const PITCH_CENTRE_BELOW_PRIOR: (f64, f64) = (0.2, 0.15);

/// The prior of the slip basis's five gains (car states).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SlipPrior {
    /// Each gain its own sigma: `slip`, `slip_lagged`, `slip_dist` (L.3a).
    /// With `slip_dist` 0 (its default) the gains over distance are off:
    /// the realistic model before (L.3d), kept for comparison.
    Independent,
    /// The default: all five tied to one physical lag with the gain sigma
    /// `slip` ([`crate::slip_prior::prior`], eq. (L.3d)).
    Tied,
}

/// 1-sigma of the prior of each calibration parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CalibrationSigma {
    /// Misalignment (both axes), rad.
    pub phi: f64,
    /// Scale factor.
    pub dk: f64,
    /// Every lever-arm component, m.
    pub lever: f64,
    /// Slip coefficient, rad per m/s^2 (used only when the slip state is
    /// on); with [`SlipPrior::Tied`] the gain sigma `sigma_k` of the five
    /// slip gains' prior (L.3d).
    pub slip: f64,
    /// Pitch compliance, rad per m/s^2 (used only when that state is on).
    pub pitch_c: f64,
    /// Each lagged slip gain, rad per m/s^2 (car states), with
    /// [`SlipPrior::Independent`] only.
    pub slip_lagged: f64,
    /// Each slip gain over distance, rad per m/s^2 (car states), with
    /// [`SlipPrior::Independent`] only. 0 by default: that model then takes
    /// the slip's lag as fixed in time, which is wrong on a car whose slip
    /// relaxes over a distance (docs/ldv-filter.md (L.3a)).
    pub slip_dist: f64,
    /// How the five slip gains' prior is formed, eq. (L.3a) or (L.3d).
    pub slip_prior: SlipPrior,
    /// Each lagged pitch gain, rad per m/s^2 (car states).
    pub pitch_lagged: f64,
    /// Roll axis depth below O_g, m (car states): the spread of real cars,
    /// so that the vertical lever arms it confounds stay honest.
    pub roll_axis: f64,
    /// Pitch centre ahead of O_g, m (car states).
    pub pitch_centre: f64,
    /// Body roll per lateral acceleration, rad per m/s^2 (car states).
    pub roll_gain: f64,
    /// Roll axis to the right of O_g, m (car states): the spread of real
    /// cars' roll-axis geometry, which the right lever arms are only seen with.
    pub roll_axis_right: f64,
    /// Pitch centre below O_g, m (car states), eq. (L.3f).
    pub pitch_centre_below: f64,
}

impl Default for CalibrationSigma {
    fn default() -> Self {
        Self {
            phi: 1.0f64.to_radians(),
            dk: 5e-3,
            lever: 1.0,
            slip: 0.5f64.to_radians(),
            pitch_c: 1.0f64.to_radians(),
            slip_lagged: 0.5f64.to_radians(),
            slip_dist: 0.0,
            slip_prior: SlipPrior::Tied,
            pitch_lagged: 0.5f64.to_radians(),
            roll_axis: ROLL_AXIS_PRIOR.1,
            pitch_centre: 2.0,
            roll_gain: 1.0f64.to_radians(),
            roll_axis_right: ROLL_AXIS_RIGHT_SIGMA,
            pitch_centre_below: PITCH_CENTRE_BELOW_PRIOR.1,
        }
    }
}
