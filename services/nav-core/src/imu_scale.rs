//! IMU scale factors and non-orthogonality, eq. (L.21)-(L.22) of
//! `docs/ldv-filter.md`. A car turns about its vertical axis and speeds up
//! along its forward one, so the errors that matter are those that act on
//! the yaw rate and on the horizontal specific force: the vertical gyro's
//! scale factor and the coupling of the yaw rate into the two other gyros
//! (each U-turn steps heading or tilt by 10-60 ppm / 5-15 arcsec of its
//! angle), the lateral and forward accelerometers' scale factors, and the
//! forward specific force seen by the lateral accelerometer (a lateral
//! velocity in proportion to the speed: a heading misalignment of the LDV to
//! the filter). The others act on gravity or on small rates and are taken
//! up by the biases.
//!
//! They are filter states ([`crate::idx::IMU_SF`]), random constants with
//! the data sheet's sigma as prior, except one: the forward accelerometer's
//! scale factor cannot be told from the LDV's with LDV-only aiding (both
//! scale the forward speed, (L.23)). As a state it only let the car's misfit
//! push dk along the unobserved direction (measured: dk's mean err/sigma
//! +0.8 on realistic cars); it is a consider parameter instead, its
//! variance added to dk's in what is reported ([`ImuSpec::dk_consider_var`]).
use crate::idx;
use crate::types::{ImuIncrement, Mat3};
use nalgebra::SMatrix;

/// Coupling of the IMU states into attitude and velocity over an epoch
/// (rows PHI then VEL, columns [`idx::IMU_SF`]).
pub type Coupling = SMatrix<f64, 6, { idx::N_IMU_SF }>;

/// What the IMU's data sheet says (1 sigma).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuSpec {
    /// Estimate the scale-factor and non-orthogonality states.
    pub estimate: bool,
    /// Gyro scale factor, 1 (1e-6 = 1 ppm).
    pub gyro_scale_sigma: f64,
    /// Gyro non-orthogonality, rad.
    pub gyro_nonorth_sigma_rad: f64,
    /// Accelerometer scale factor, 1.
    pub accel_scale_sigma: f64,
    /// Accelerometer non-orthogonality, rad.
    pub accel_nonorth_sigma_rad: f64,
    /// States carried as consider (Schmidt) parameters, [`idx::IMU_SF`]
    /// order: never updated (they keep the data sheet's sigma), their
    /// uncertainty still flows into the other states' covariance (L.21a).
    pub consider: [bool; idx::N_IMU_SF],
}

impl ImuSpec {
    /// Not estimated (the paper's model).
    pub fn off() -> Self {
        Self {
            estimate: false,
            gyro_scale_sigma: 0.0,
            gyro_nonorth_sigma_rad: 0.0,
            accel_scale_sigma: 0.0,
            accel_nonorth_sigma_rad: 0.0,
            consider: [false; idx::N_IMU_SF],
        }
    }

    /// Prior sigmas in [`idx::IMU_SF`] order.
    pub fn sigmas(&self) -> [f64; idx::N_IMU_SF] {
        [
            self.gyro_scale_sigma,
            self.gyro_nonorth_sigma_rad,
            self.gyro_nonorth_sigma_rad,
            self.accel_scale_sigma,
            self.accel_nonorth_sigma_rad,
        ]
    }

    /// Variance the forward accelerometer's scale factor adds to dk's
    /// (consider parameter, (L.23)); 0 when not modelled.
    pub fn dk_consider_var(&self) -> f64 {
        if self.estimate {
            self.accel_scale_sigma * self.accel_scale_sigma
        } else {
            0.0
        }
    }

    /// Check the fields; the name of the first bad one.
    pub fn check(&self) -> Result<(), (&'static str, String)> {
        let names = [
            "imu.gyro_scale_sigma",
            "imu.gyro_nonorth_sigma_rad",
            "imu.accel_scale_sigma",
            "imu.accel_nonorth_sigma_rad",
        ];
        let vals = [
            self.gyro_scale_sigma,
            self.gyro_nonorth_sigma_rad,
            self.accel_scale_sigma,
            self.accel_nonorth_sigma_rad,
        ];
        for (n, v) in names.iter().zip(vals) {
            if !(v.is_finite() && (0.0..=0.01).contains(&v)) || (self.estimate && v == 0.0) {
                return Err((n, format!("must be in (0, 0.01] when estimated, got {v}")));
            }
        }
        Ok(())
    }
}

impl Default for ImuSpec {
    /// A navigation-grade IMU: scale factors 40 ppm, non-orthogonality 10
    /// arcsec (1 sigma; data-sheet limits of 60 ppm and 15 arcsec).
    fn default() -> Self {
        let arcsec = std::f64::consts::PI / 180.0 / 3600.0;
        Self {
            estimate: true,
            gyro_scale_sigma: 40e-6,
            gyro_nonorth_sigma_rad: 10.0 * arcsec,
            accel_scale_sigma: 40e-6,
            accel_nonorth_sigma_rad: 10.0 * arcsec,
            // The vertical gyro's scale factor, the yaw rate seen by the
            // forward gyro and the right accelerometer's scale factor: a
            // realistic car's turns alias into them (L.21a).
            consider: [true, false, true, true, false],
        }
    }
}

/// The estimated errors ([`idx::IMU_SF`] order): measured = (1 + s) true
/// on a scaled axis, `x += n z` for a coupling `n` of axis z into axis x.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct ImuScale {
    /// As an array in [`idx::IMU_SF`] order: gyro z scale, yaw rate into
    /// gyro x, into gyro y; accelerometer x scale, forward (y) specific
    /// force into x.
    pub x: [f64; idx::N_IMU_SF],
}

impl ImuScale {
    /// Take the estimated errors out of an increment, eq. (L.21).
    pub fn correct(&self, inc: &ImuIncrement) -> ImuIncrement {
        let [gz, gxz, gyz, ax, axy] = self.x;
        let (th, dv) = (inc.d_theta_b, inc.d_v_b);
        let mut out = *inc;
        out.d_theta_b[0] -= gxz * th[2];
        out.d_theta_b[1] -= gyz * th[2];
        out.d_theta_b[2] -= gz * th[2];
        out.d_v_b[0] -= ax * dv[0] + axy * dv[1];
        out
    }

    /// The coupling over one epoch of (corrected) increment `inc` at
    /// attitude `c_nb`, eq. (L.22): `phi += -c_nb d(theta error)`,
    /// `dv += c_nb d(v error)`.
    pub fn coupling(c_nb: &Mat3, inc: &ImuIncrement) -> Coupling {
        let (th, dv) = (inc.d_theta_b, inc.d_v_b);
        let mut b = Coupling::zeros();
        let col = |b: &mut Coupling, j: usize, r: usize, v: nalgebra::Vector3<f64>| {
            b.fixed_view_mut::<3, 1>(r, j).copy_from(&v);
        };
        col(&mut b, 0, 0, -c_nb.column(2) * th[2]);
        col(&mut b, 1, 0, -c_nb.column(0) * th[2]);
        col(&mut b, 2, 0, -c_nb.column(1) * th[2]);
        col(&mut b, 3, 3, c_nb.column(0) * dv[0]);
        col(&mut b, 4, 3, c_nb.column(0) * dv[1]);
        b
    }
}
