//! Basic value types shared by the core's modules.
use nalgebra::{SMatrix, SVector, UnitQuaternion};

/// A 3-vector of `f64`.
pub type Vec3 = SVector<f64, 3>;
/// A 3x3 matrix of `f64`.
pub type Mat3 = SMatrix<f64, 3, 3>;

/// Geodetic position on the WGS-84 ellipsoid.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Geodetic {
    /// Geodetic latitude, rad.
    pub lat_rad: f64,
    /// Longitude, rad.
    pub lon_rad: f64,
    /// Height above the ellipsoid, m.
    pub h_m: f64,
}

impl Geodetic {
    /// Build from degrees and metres.
    pub fn from_deg(lat_deg: f64, lon_deg: f64, h_m: f64) -> Self {
        Self {
            lat_rad: lat_deg.to_radians(),
            lon_rad: lon_deg.to_radians(),
            h_m,
        }
    }

    /// As the position-error-state vector layout `[lat, lon, h]` (rad, rad, m).
    pub fn as_vec(&self) -> Vec3 {
        Vec3::new(self.lat_rad, self.lon_rad, self.h_m)
    }

    /// From a `[lat, lon, h]` vector (rad, rad, m).
    pub fn from_vec(v: &Vec3) -> Self {
        Self {
            lat_rad: v[0],
            lon_rad: v[1],
            h_m: v[2],
        }
    }

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.lat_rad.is_finite() && self.lon_rad.is_finite() && self.h_m.is_finite()
    }
}

/// One IMU epoch as increments over `(t_s - dt_s, t_s]`, b axes (R-F-U).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuIncrement {
    /// End time of the interval, s.
    pub t_s: f64,
    /// Interval length, s.
    pub dt_s: f64,
    /// Angle increment, integral of `w_ib_b`, rad.
    pub d_theta_b: Vec3,
    /// Velocity increment, integral of `f_b`, m/s.
    pub d_v_b: Vec3,
}

impl ImuIncrement {
    /// From mean rates over the interval (rad/s, m/s^2).
    pub fn from_rates(t_s: f64, dt_s: f64, w_ib_b: Vec3, f_b: Vec3) -> Self {
        Self {
            t_s,
            dt_s,
            d_theta_b: w_ib_b * dt_s,
            d_v_b: f_b * dt_s,
        }
    }

    /// True when all fields are finite.
    pub fn is_finite(&self) -> bool {
        self.t_s.is_finite()
            && self.dt_s.is_finite()
            && self.d_theta_b.iter().all(|x| x.is_finite())
            && self.d_v_b.iter().all(|x| x.is_finite())
    }
}

/// Navigation state of the point the IMU measures (O_b).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct NavState {
    /// Time of validity, s.
    pub t_s: f64,
    /// Attitude, b to n.
    pub q_nb: UnitQuaternion<f64>,
    /// Ground velocity in n axes (E, N, U), m/s.
    pub v_n: Vec3,
    /// Position.
    pub pos: Geodetic,
}

impl NavState {
    /// Attitude as a direction-cosine matrix, b to n.
    pub fn c_nb(&self) -> Mat3 {
        self.q_nb.to_rotation_matrix().into_inner()
    }
}
