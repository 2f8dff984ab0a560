//! Running the core over files: time-ordered merge of IMU and LDV, progress bar.
use nav_core::navigator::{LdvSample, Navigator, NavigatorState};
use nav_core::ImuIncrement;
use nav_io::LdvRow;

/// Progress bar over IMU epochs, shown on a terminal for runs over a second.
pub fn progress(n: usize, what: &str) -> indicatif::ProgressBar {
    let pb = indicatif::ProgressBar::new(n as u64);
    pb.set_style(
        indicatif::ProgressStyle::with_template(
            "{msg} [{bar:40}] {percent:>3}% {elapsed}/{duration}",
        )
        .expect("static template")
        .progress_chars("=> "),
    );
    pb.set_message(what.to_string());
    pb
}

/// Counts of what the run rejected, for the report.
#[derive(Debug, Default, Clone, Copy)]
pub struct InputErrors {
    pub imu: u64,
    pub ldv: u64,
}

/// Feed IMU epochs and LDV readings in time order; `on_ldv` sees the state
/// after every LDV reading that reached the filter.
pub fn feed(
    nav: &mut Navigator,
    imu: &[ImuIncrement],
    ldv: &[LdvRow],
    pb: &indicatif::ProgressBar,
    mut on_ldv: impl FnMut(&LdvRow, &NavigatorState),
) -> InputErrors {
    let mut errs = InputErrors::default();
    let mut j = 0;
    for (k, s) in imu.iter().enumerate() {
        if nav.push_imu(s).is_err() {
            errs.imu += 1;
        }
        while j < ldv.len() && ldv[j].t_s <= s.t_s {
            let l = &ldv[j];
            match nav.push_ldv(&LdvSample {
                t_s: l.t_s,
                speed_mps: l.speed_mps,
            }) {
                Ok(nav_core::ldv_filter::LdvOutcome::Aligning) => {}
                Ok(_) => on_ldv(l, &nav.state()),
                Err(_) => errs.ldv += 1,
            }
            j += 1;
        }
        if k % 4096 == 0 {
            pb.set_position(k as u64);
        }
    }
    pb.finish_and_clear();
    errs
}
