//! WGS-84 Earth model: radii of curvature, normal gravity, Earth and
//! transport rates in ENU, geodetic/ECEF/local-ENU conversions.
//! Equations are numbered as in `docs/earth-and-mechanisation.md`.
use crate::lat_trig::LatTrig;
use crate::types::{Geodetic, Mat3, Vec3};

/// WGS-84 semi-major axis, m.
pub const A: f64 = 6_378_137.0;
/// WGS-84 flattening.
pub const F: f64 = 1.0 / 298.257_223_563;
/// First eccentricity squared.
pub const E2: f64 = F * (2.0 - F);
/// Earth rotation rate, rad/s.
pub const W_IE: f64 = 7.292_115_146_7e-5;
/// Normal gravity at the equator, m/s^2.
pub const GAMMA_E: f64 = 9.780_325_335_9;
/// Somigliana constant k = (b * gamma_p - a * gamma_e) / (a * gamma_e).
pub const SOMIGLIANA_K: f64 = 0.001_931_852_652_41;
/// m = w^2 a^2 b / GM.
pub const GRAV_M: f64 = 0.003_449_786_506_84;
/// Standard gravity used for unit conversions (1 g), m/s^2.
pub const G0: f64 = 9.806_65;

/// Radii of curvature at a latitude: meridian `rm` and prime vertical `rn`, eq. (E.1).
#[derive(Debug, Clone, Copy)]
pub struct Radii {
    /// Meridian radius of curvature, m.
    pub rm: f64,
    /// Prime-vertical radius of curvature, m.
    pub rn: f64,
}

/// Eq. (E.1): `RM = a (1-e^2) / (1 - e^2 sin^2 L)^1.5`, `RN = a / sqrt(1 - e^2 sin^2 L)`.
#[inline]
pub fn radii(lat_rad: f64) -> Radii {
    radii_t(&LatTrig::new(lat_rad))
}

/// [`radii`] from a latitude's [`LatTrig`].
#[inline]
pub fn radii_t(t: &LatTrig) -> Radii {
    let s = t.sin;
    let w = 1.0 - E2 * s * s;
    let sw = w.sqrt();
    Radii {
        rm: A * (1.0 - E2) / (w * sw),
        rn: A / sw,
    }
}

/// Normal gravity magnitude at latitude and height, eq. (E.2): Somigliana on
/// the ellipsoid with the second-order height correction.
#[inline]
pub fn gravity(lat_rad: f64, h_m: f64) -> f64 {
    gravity_t(&LatTrig::new(lat_rad), h_m)
}

/// [`gravity`] from a latitude's [`LatTrig`].
#[inline]
pub fn gravity_t(t: &LatTrig, h_m: f64) -> f64 {
    let s2 = t.sin.powi(2);
    let g0 = GAMMA_E * (1.0 + SOMIGLIANA_K * s2) / (1.0 - E2 * s2).sqrt();
    g0 * (1.0 - 2.0 / A * (1.0 + F + GRAV_M - 2.0 * F * s2) * h_m + 3.0 * h_m * h_m / (A * A))
}

/// Partial derivatives of [`gravity`] with respect to latitude and height,
/// `(dg/dL, dg/dh)`, computed analytically from eq. (E.2).
pub fn gravity_partials(lat_rad: f64, h_m: f64) -> (f64, f64) {
    gravity_partials_t(&LatTrig::new(lat_rad), h_m)
}

/// [`gravity_partials`] from a latitude's [`LatTrig`].
pub fn gravity_partials_t(t: &LatTrig, h_m: f64) -> (f64, f64) {
    let (s, c) = (t.sin, t.cos);
    let s2 = s * s;
    let w = 1.0 - E2 * s2;
    let g0 = GAMMA_E * (1.0 + SOMIGLIANA_K * s2) / w.sqrt();
    let dg0_ds2 =
        GAMMA_E * (SOMIGLIANA_K / w.sqrt() + (1.0 + SOMIGLIANA_K * s2) * 0.5 * E2 / (w * w.sqrt()));
    let ds2_dl = 2.0 * s * c;
    let hc = 1.0 - 2.0 / A * (1.0 + F + GRAV_M - 2.0 * F * s2) * h_m + 3.0 * h_m * h_m / (A * A);
    let dhc_ds2 = 2.0 / A * 2.0 * F * h_m;
    let dg_dl = (dg0_ds2 * hc + g0 * dhc_ds2) * ds2_dl;
    let dg_dh = g0 * (-2.0 / A * (1.0 + F + GRAV_M - 2.0 * F * s2) + 6.0 * h_m / (A * A));
    (dg_dl, dg_dh)
}

/// Gravity vector in n (ENU): `[0, 0, -g]`.
#[inline]
pub fn g_n(pos: &Geodetic) -> Vec3 {
    g_n_t(pos, &LatTrig::new(pos.lat_rad))
}

/// [`g_n`] with `t` the [`LatTrig`] of `pos.lat_rad`.
#[inline]
pub fn g_n_t(pos: &Geodetic, t: &LatTrig) -> Vec3 {
    Vec3::new(0.0, 0.0, -gravity_t(t, pos.h_m))
}

/// Earth rate in n axes, eq. (E.3): `w_ie_n = [0, w cos L, w sin L]`.
#[inline]
pub fn w_ie_n(lat_rad: f64) -> Vec3 {
    w_ie_n_t(&LatTrig::new(lat_rad))
}

/// [`w_ie_n`] from a latitude's [`LatTrig`].
#[inline]
pub fn w_ie_n_t(t: &LatTrig) -> Vec3 {
    Vec3::new(0.0, W_IE * t.cos, W_IE * t.sin)
}

/// Transport rate in n axes, eq. (E.4):
/// `w_en_n = [-vN/(RM+h), vE/(RN+h), vE tan L/(RN+h)]`.
#[inline]
pub fn w_en_n(pos: &Geodetic, v_n: &Vec3) -> Vec3 {
    w_en_n_t(pos, &LatTrig::new(pos.lat_rad), v_n)
}

/// [`w_en_n`] with `t` the [`LatTrig`] of `pos.lat_rad`.
#[inline]
pub fn w_en_n_t(pos: &Geodetic, t: &LatTrig, v_n: &Vec3) -> Vec3 {
    w_en_n_r(&radii_t(t), pos.h_m, t, v_n)
}

/// [`w_en_n`] from the radii `r` and [`LatTrig`] `t` of the latitude, at height `h_m`.
#[inline]
pub fn w_en_n_r(r: &Radii, h_m: f64, t: &LatTrig, v_n: &Vec3) -> Vec3 {
    let rmh = r.rm + h_m;
    let rnh = r.rn + h_m;
    Vec3::new(-v_n[1] / rmh, v_n[0] / rnh, v_n[0] * t.tan() / rnh)
}

/// Rate of change of `[lat, lon, h]` for a velocity, eq. (E.5).
#[inline]
pub fn pos_rate(pos: &Geodetic, v_n: &Vec3) -> Vec3 {
    let r = radii(pos.lat_rad);
    Vec3::new(
        v_n[1] / (r.rm + pos.h_m),
        v_n[0] / ((r.rn + pos.h_m) * pos.lat_rad.cos()),
        v_n[2],
    )
}

/// `c_en`: maps n (ENU at `pos`) axes to ECEF axes; its columns are E, N, U.
pub fn c_en(pos: &Geodetic) -> Mat3 {
    let (sl, cl) = pos.lat_rad.sin_cos();
    let (so, co) = pos.lon_rad.sin_cos();
    Mat3::new(-so, -sl * co, cl * co, co, -sl * so, cl * so, 0.0, cl, sl)
}

/// Geodetic to ECEF position, m.
pub fn to_ecef(pos: &Geodetic) -> Vec3 {
    let r = radii(pos.lat_rad);
    let (sl, cl) = pos.lat_rad.sin_cos();
    let (so, co) = pos.lon_rad.sin_cos();
    Vec3::new(
        (r.rn + pos.h_m) * cl * co,
        (r.rn + pos.h_m) * cl * so,
        (r.rn * (1.0 - E2) + pos.h_m) * sl,
    )
}

/// ECEF to geodetic by fixed-point iteration on latitude (converges to
/// 1e-12 rad in a few iterations near the surface).
pub fn from_ecef(r: &Vec3) -> Geodetic {
    let p = (r[0] * r[0] + r[1] * r[1]).sqrt();
    let lon = r[1].atan2(r[0]);
    let mut lat = r[2].atan2(p * (1.0 - E2));
    for _ in 0..8 {
        let rn = radii(lat).rn;
        let h = p / lat.cos() - rn;
        let next = r[2].atan2(p * (1.0 - E2 * rn / (rn + h)));
        let done = (next - lat).abs() < 1e-15;
        lat = next;
        if done {
            break;
        }
    }
    let rn = radii(lat).rn;
    // Height from whichever formula is better conditioned at this latitude.
    let h = if lat.cos().abs() > 0.1 {
        p / lat.cos() - rn
    } else {
        r[2] / lat.sin() - rn * (1.0 - E2)
    };
    Geodetic {
        lat_rad: lat,
        lon_rad: lon,
        h_m: h,
    }
}

/// Exact local ENU offset of `p` from `origin` (in the tangent frame at `origin`), m.
pub fn enu_offset(origin: &Geodetic, p: &Geodetic) -> Vec3 {
    c_en(origin).transpose() * (to_ecef(p) - to_ecef(origin))
}

/// Inverse of [`enu_offset`]: the point at ENU offset `d_enu` from `origin`.
pub fn offset_to_geodetic(origin: &Geodetic, d_enu: &Vec3) -> Geodetic {
    from_ecef(&(to_ecef(origin) + c_en(origin) * d_enu))
}

/// Horizontal distance in m between two nearby points (exact ENU offset, up dropped).
pub fn horizontal_distance(a: &Geodetic, b: &Geodetic) -> f64 {
    let d = enu_offset(a, b);
    (d[0] * d[0] + d[1] * d[1]).sqrt()
}

/// Convert a position difference `[dlat, dlon, dh]` to ENU metres at `pos`
/// (first order), eq. (E.6).
pub fn dpos_to_enu(pos: &Geodetic, dp: &Vec3) -> Vec3 {
    let r = radii(pos.lat_rad);
    Vec3::new(
        dp[1] * (r.rn + pos.h_m) * pos.lat_rad.cos(),
        dp[0] * (r.rm + pos.h_m),
        dp[2],
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gravity_known_values() {
        // WGS-84 normal gravity: 9.7803253359 at the equator, 9.8321849379 at the pole.
        assert!((gravity(0.0, 0.0) - 9.780_325_335_9).abs() < 1e-9);
        assert!((gravity(std::f64::consts::FRAC_PI_2, 0.0) - 9.832_184_937_9).abs() < 1e-8);
        // Free-air gradient about -3.086e-6 s^-2.
        let (_, dgdh) = gravity_partials(0.5, 0.0);
        assert!((dgdh + 3.086e-6).abs() < 1e-8, "{dgdh}");
    }

    #[test]
    fn gravity_partials_match_finite_differences() {
        for &(lat, h) in &[(0.3, 10.0), (0.492, 50.0), (-1.0, 2000.0)] {
            let (dl, dh) = gravity_partials(lat, h);
            // Step 1e-4 rad: truncation ~1e-8 g, round-off ~1e-11 relative.
            let e = 1e-4;
            let fl = (gravity(lat + e, h) - gravity(lat - e, h)) / (2.0 * e);
            let fh = (gravity(lat, h + 1.0) - gravity(lat, h - 1.0)) / 2.0;
            assert!((dl - fl).abs() < 1e-6 * fl.abs().max(1e-3), "{dl} {fl}");
            assert!((dh - fh).abs() < 1e-11, "{dh} {fh}");
        }
    }

    #[test]
    fn radii_known_values() {
        let r = radii(0.0);
        assert!((r.rn - A).abs() < 1e-6);
        assert!((r.rm - A * (1.0 - E2)).abs() < 1e-6);
    }

    #[test]
    fn ecef_round_trip() {
        for &(la, lo, h) in &[
            (28.2, 112.9, 50.0),
            (-45.0, -170.0, 3000.0),
            (89.9, 0.0, -10.0),
            (0.0, 0.0, 0.0),
        ] {
            let p = Geodetic::from_deg(la, lo, h);
            let q = from_ecef(&to_ecef(&p));
            assert!((q.lat_rad - p.lat_rad).abs() < 1e-13);
            assert!((q.lon_rad - p.lon_rad).abs() < 1e-13);
            assert!((q.h_m - p.h_m).abs() < 1e-6);
        }
    }

    #[test]
    fn enu_offset_round_trip_and_first_order() {
        let o = Geodetic::from_deg(28.2, 112.9, 50.0);
        let d = Vec3::new(1234.5, -2345.6, 12.3);
        let p = offset_to_geodetic(&o, &d);
        assert!((enu_offset(&o, &p) - d).norm() < 1e-6);
        // For a small offset the first-order conversion agrees.
        let dp = Vec3::new(1e-6, 2e-6, 0.5);
        let q = Geodetic::from_vec(&(o.as_vec() + dp));
        assert!((enu_offset(&o, &q) - dpos_to_enu(&o, &dp)).norm() < 1e-3);
    }

    #[test]
    fn c_en_columns_are_enu() {
        let o = Geodetic::from_deg(28.2, 112.9, 0.0);
        let c = c_en(&o);
        assert!((c.transpose() * c - Mat3::identity()).norm() < 1e-15);
        // Up column is the ellipsoid normal: moving up changes only height.
        let p = from_ecef(&(to_ecef(&o) + c.column(2) * 10.0));
        assert!((p.h_m - 10.0).abs() < 1e-6 && (p.lat_rad - o.lat_rad).abs() < 1e-12);
    }
}
