//! Feeding a recording to the core in time order.
use crate::Recording;
use nav_core::navigator::{LdvSample, Navigator};
use nav_core::ImuIncrement;

/// A navigator with default filter settings for `rec`, aligning over its
/// first `static_s` seconds (the coarse part a fifteenth of it, 1 to 60 s):
/// the set-up of the throughput benchmarks.
pub fn navigator(rec: &Recording, static_s: f64) -> Navigator {
    let mut ins = nav_core::InsConfig::new(rec.config.start);
    ins.static_s = static_s;
    ins.coarse_s = nav_core::settings::coarse_s_for(static_s);
    Navigator::new(nav_core::navigator::NavigatorConfig {
        ins,
        ldv: Default::default(),
    })
    .expect("default configuration is valid")
}

/// The LDV readings of a recording as the navigator takes them.
pub fn ldv_samples(rec: &Recording) -> Vec<LdvSample> {
    rec.ldv
        .iter()
        .map(|l| LdvSample {
            t_s: l.t_s,
            speed_mps: l.speed_mps,
        })
        .collect()
}

/// Push one IMU epoch and after it the readings `ldv[*next..]` up to its
/// time (so every reading is used at once, with interpolation), advancing
/// `next`. Returns how many of them the navigator refused.
pub fn push_epoch(
    nav: &mut Navigator,
    s: &ImuIncrement,
    ldv: &[LdvSample],
    next: &mut usize,
) -> u64 {
    let mut errors = u64::from(nav.push_imu(s).is_err());
    while let Some(l) = ldv.get(*next).filter(|l| l.t_s <= s.t_s) {
        errors += u64::from(nav.push_ldv(l).is_err());
        *next += 1;
    }
    errors
}

/// [`push_epoch`] over the whole recording; calls `each` after every IMU
/// epoch with its index. Errors from the navigator are counted.
pub fn replay(
    rec: &Recording,
    nav: &mut Navigator,
    mut each: impl FnMut(usize, &mut Navigator),
) -> u64 {
    let ldv = ldv_samples(rec);
    let (mut next, mut errors) = (0, 0);
    for (k, s) in rec.imu.iter().enumerate() {
        errors += push_epoch(nav, s, &ldv, &mut next);
        each(k, nav);
    }
    errors
}
