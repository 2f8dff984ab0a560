//! The LDV side of the engine: a released reading to the navigator, and
//! the velocity message of every reading it used (at once, or later from
//! its queue, once the IMU epochs cover the reading's window: docs/ldv-filter.md
//! (L.17)), then a calibration message when one is due.
use super::{add_counters, msgs, Fusion, LdvIn, Out, PENDING_LDV};
use nav_core::ldv_filter::LdvOutcome;
use nav_core::navigator::{LdvSample as NavLdv, NavigatorState};
use nav_core::Phase;

impl Fusion {
    pub(super) fn step_ldv(&mut self, x: &LdvIn) {
        let speed = x.s.speed_mps;
        let navigating = self
            .nav
            .as_ref()
            .is_some_and(|n| n.phase() == Phase::Navigating);
        if !navigating {
            self.det.push_speed(speed);
            return;
        }
        let Some(nav) = self.nav.as_mut() else { return };
        let l = NavLdv {
            t_s: x.t_us as f64 * 1e-6,
            speed_mps: speed,
        };
        let outcome = match nav.push_ldv(&l) {
            Ok(o) => o,
            Err(_) => return, // counted by the navigator (late / invalid)
        };
        if outcome == LdvOutcome::Queued {
            // Oldest gives way if the navigator holds more than we track.
            let slot = (0..PENDING_LDV)
                .find(|&i| self.pending_ldv[i].is_none())
                .unwrap_or_else(|| {
                    (0..PENDING_LDV)
                        .min_by_key(|&i| self.pending_ldv[i].map_or(i64::MAX, |p| p.t_us))
                        .unwrap_or(0)
                });
            self.pending_ldv[slot] = Some(*x);
            return;
        }
        if outcome == LdvOutcome::Aligning {
            return;
        }
        let st = nav.state();
        self.emit_velocity(st, outcome, x);
    }

    /// The velocity message of LDV input `x` used with `outcome`, then a
    /// calibration message if one is due.
    fn emit_velocity(&mut self, st: NavigatorState, outcome: LdvOutcome, x: &LdvIn) {
        if let LdvOutcome::Updated { nis } = outcome {
            self.nis_sum += nis;
            self.nis_n += 1;
        }
        let Some(nav) = self.nav.as_mut() else { return };
        let Some(p) = nav.covariance() else { return };
        let t_nav = x.t_us.max(0) as u64;
        let mut v = msgs::velocity_msg(&st, p, outcome, x.s.speed_mps, t_nav);
        v.source_seq = x.s.seq;
        v.source_t_ns = x.s.t_ns;
        self.emit(Out::Velocity(v));
        self.maybe_calibration(&st, x.t_us);
    }

    /// Velocity messages of the queued LDV inputs the last IMU epoch used.
    pub(super) fn emit_processed(&mut self) {
        loop {
            let Some(nav) = self.nav.as_mut() else { return };
            let Some(done) = nav.take_processed() else {
                return;
            };
            let t_us = (done.sample.t_s * 1e6).round() as i64;
            let Some(i) =
                (0..PENDING_LDV).find(|&i| self.pending_ldv[i].is_some_and(|p| p.t_us == t_us))
            else {
                continue;
            };
            let Some(x) = self.pending_ldv[i].take() else {
                continue;
            };
            if matches!(done.outcome, LdvOutcome::Late) {
                continue;
            }
            let mut st = nav.state();
            st.velocity = done.velocity;
            self.emit_velocity(st, done.outcome, &x);
        }
    }

    fn maybe_calibration(&mut self, st: &NavigatorState, t_us: i64) {
        let vals = st.cal.as_array();
        let since = self.last_cal_us.map_or(i64::MAX, |l| t_us - l);
        let moved = vals
            .iter()
            .zip(&self.last_cal_values)
            .zip(&st.cal_sigma)
            .any(|((v, l), s)| (v - l).abs() > 0.1 * s);
        if since >= 1_000_000 || (moved && since >= 100_000) {
            self.last_cal_us = Some(t_us);
            self.last_cal_values = vals;
            let counters = add_counters(&self.carried, &st.counters);
            let m = msgs::calibration_msg(
                st,
                &counters,
                &self.nav_cfg.ldv.meas,
                self.from_file,
                self.saved_generation,
                self.save_failed,
                t_us.max(0) as u64,
            );
            self.emit(Out::Calibration(m));
        }
    }
}
