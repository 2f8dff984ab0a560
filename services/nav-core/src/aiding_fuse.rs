//! The gated update of one group of readings (L.10c)-(L.13), (L.15b), its
//! NHC rows prewhitened (L.10h), and its residuals into the row statistics
//! (L.10d).
use super::Aided;
use crate::ldv_filter::{LdvOutcome, XVec};
use crate::ldv_pair::Group;
use crate::types::{Mat3, Vec3};

impl Aided {
    /// The gated update of one group of readings (L.10c)-(L.13), (L.15b),
    /// and its residuals into the row-noise statistics (L.10d).
    pub(super) fn fuse(&mut self, g: &Group) -> (Option<XVec>, LdvOutcome) {
        if self.filt.whitening() {
            return self.fuse_whitened(g);
        }
        // (L.10c): each row's white variance times its correlation factor.
        let nz = &self.filt.noise;
        let var_m: [f64; 3] = std::array::from_fn(|i| g.scale * nz.variance(i, g.var_c[i]));
        let r = g.c_nm * Mat3::from_diagonal(&Vec3::from(var_m)) * g.c_nm.transpose();
        let ct = g.c_nm.transpose();
        let r_m = ct * g.z;
        // (L.20) the forward residual relative to the reading, for the
        // lock-out watch's recovery.
        self.filt.gate.note_residual((r_m[1] / g.y_mps).abs());
        let (dx, out, s) = self.filt.update(&g.z, &g.h, &r, g.readings);
        let s_m = s.filter(|_| g.full).map(|s| ct * s * g.c_nm);
        self.record(g.t_s, &out, s_m.as_ref(), &r_m, &var_m);
        (dx, out)
    }

    /// After an update: its NIS, and (L.10d) the rows' residuals `r_m` and
    /// the state part of their variance (m axes, from the innovation
    /// covariance `s_m` less the rows' `var_m`) into the noise statistics,
    /// when `s_m` is given (a full update).
    fn record(
        &mut self,
        t_s: f64,
        out: &LdvOutcome,
        s_m: Option<&Mat3>,
        r_m: &Vec3,
        var_m: &[f64; 3],
    ) {
        if let LdvOutcome::Updated { nis } | LdvOutcome::Gated { nis } = *out {
            self.last_nis = nis;
        }
        if let Some(s_m) = s_m {
            let hph: [f64; 3] = std::array::from_fn(|i| s_m[(i, i)] - var_m[i]);
            let sd: [f64; 3] = std::array::from_fn(|i| s_m[(i, i)]);
            self.filt.noise.push(t_s, &(*r_m).into(), &hph, &sd);
        }
    }

    /// [`Aided::fuse`] with the NHC rows prewhitened, eq. (L.10h): the
    /// update in m axes (the rows' own), each whitened row with the
    /// measured variance of the whitened residuals (L.10c), which then
    /// feed the row statistics.
    fn fuse_whitened(&mut self, g: &Group) -> (Option<XVec>, LdvOutcome) {
        let ct = g.c_nm.transpose();
        let (z_m, h_m) = (ct * g.z, ct * g.h);
        self.filt.gate.note_residual((z_m[1] / g.y_mps).abs());
        let hph_raw = self.filt.hph_diag(&h_m);
        let w = self.filt.whiten.whiten(g.t_s, &z_m, &h_m, g.full);
        let nz = &self.filt.noise;
        let var_m: [f64; 3] =
            std::array::from_fn(|i| g.scale * nz.variance(i, g.var_c[i]) * w.var_scale[i]);
        let r = Mat3::from_diagonal(&Vec3::from(var_m));
        let (dx, out, s) = self.filt.update(&w.z, &w.h, &r, g.readings);
        self.filt
            .whiten
            .push(g.t_s, &z_m, &h_m, &hph_raw, dx.as_ref(), g.full);
        // Only steady whitened rows describe the statistics' noise.
        let s_m = s.filter(|_| g.full && w.steady);
        self.record(g.t_s, &out, s_m.as_ref(), &w.z, &var_m);
        (dx, out)
    }
}
