//! Feeding a recording to the core in time order.
use crate::Recording;
use nav_core::navigator::{LdvSample, Navigator};

/// Push every IMU epoch and, after each, the LDV readings up to its time
/// (so every reading is used at once, with interpolation). Calls `each` after
/// every IMU epoch with its index. Errors from the navigator are counted.
pub fn replay(
    rec: &Recording,
    nav: &mut Navigator,
    mut each: impl FnMut(usize, &mut Navigator),
) -> u64 {
    let mut j = 0;
    let mut errors = 0;
    for (k, s) in rec.imu.iter().enumerate() {
        if nav.push_imu(s).is_err() {
            errors += 1;
        }
        while j < rec.ldv.len() && rec.ldv[j].t_s <= s.t_s {
            let l = &rec.ldv[j];
            if nav
                .push_ldv(&LdvSample {
                    t_s: l.t_s,
                    speed_mps: l.speed_mps,
                })
                .is_err()
            {
                errors += 1;
            }
            j += 1;
        }
        each(k, nav);
    }
    errors
}
