//! The static start every offline tool needs: where the car stood and how long.
use nav_core::Geodetic;

/// `--lat --lon --h [--static-s]`.
#[derive(clap::Args, Clone, Debug)]
pub struct SiteArgs {
    /// Latitude of the static start, deg.
    #[arg(long, allow_negative_numbers = true)]
    pub lat: f64,
    /// Longitude, deg.
    #[arg(long, allow_negative_numbers = true)]
    pub lon: f64,
    /// Ellipsoidal height, m.
    #[arg(long, allow_negative_numbers = true)]
    pub h: f64,
    /// Length of the static start, s.
    #[arg(long, default_value_t = 900.0)]
    pub static_s: f64,
}

impl SiteArgs {
    /// The position.
    pub fn position(&self) -> Geodetic {
        Geodetic::from_deg(self.lat, self.lon, self.h)
    }
}
