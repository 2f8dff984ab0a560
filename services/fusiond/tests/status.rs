//! The status report's period alarms (`Fusion::report`): INPUT_DROPPED when
//! an input was refused since the last report, CLOCK_MISMATCH when most of
//! the period's LDV readings came too late, both cleared by a clean period;
//! rates over the period.
use fusiond::config::FusionConfig;
use fusiond::engine::{Fusion, StreamCounts};
use ldvnav_types::alarms;
use nav_sim::{drives, simulate, SimConfig};

mod common;

const T0_US: u64 = 5_000_000;

fn engine() -> Fusion {
    let cfg = FusionConfig::at_site(28.2, 112.9, 50.0, 30.0);
    Fusion::new(&cfg, None).unwrap()
}

fn counts(received: u64) -> StreamCounts {
    StreamCounts {
        received,
        ..Default::default()
    }
}

#[test]
fn period_alarms_rise_and_clear() {
    let rec = simulate(&drives::short_drive(60.0, 30.0), &SimConfig::paper(1));
    let (imu, ldv) = common::samples(&rec, T0_US);
    let mut f = engine();
    let feed_with = |f: &mut Fusion, from: usize, to: usize, with_ldv: bool| {
        for k in from..to {
            f.push_imu(&imu[k], imu[k].t_ns);
            if with_ldv && k % 2 == 0 {
                f.push_ldv(&ldv[k / 2], ldv[k / 2].t_ns + 200_000);
            }
            while f.pop_output().is_some() {}
        }
    };
    let feed = |f: &mut Fusion, from: usize, to: usize| feed_with(f, from, to, true);
    // A clean second: no period alarm, rates from the counts.
    feed(&mut f, 0, 200);
    let s = f.report(counts(200), counts(100), 1.0, 1, 0);
    assert_eq!(
        s.alarms & (alarms::INPUT_DROPPED | alarms::CLOCK_MISMATCH),
        0,
        "{:#x}",
        s.alarms
    );
    assert_eq!((s.imu_rate_hz, s.ldv_rate_hz), (200.0, 100.0));
    // An invalid IMU sample: INPUT_DROPPED for this period only.
    let mut bad = imu[200];
    bad.d_v_mps[1] = f64::NAN;
    f.push_imu(&bad, bad.t_ns);
    feed(&mut f, 201, 400);
    let s = f.report(counts(400), counts(200), 1.0, 2, 0);
    assert_ne!(s.alarms & alarms::INPUT_DROPPED, 0);
    assert_eq!(s.invalid, 1);
    feed(&mut f, 400, 600);
    let s = f.report(counts(600), counts(300), 1.0, 3, 0);
    assert_eq!(
        s.alarms & alarms::INPUT_DROPPED,
        0,
        "cleared by a clean period"
    );
    // Duplicates the subscriber dropped count too.
    let s = f.report(
        StreamCounts {
            received: 600,
            duplicates: 3,
            ..Default::default()
        },
        counts(300),
        1.0,
        4,
        0,
    );
    assert_ne!(s.alarms & alarms::INPUT_DROPPED, 0);
    assert_eq!(s.duplicates, 3);
    // The LDV's clock 2 s behind: every reading of the period too late.
    feed_with(&mut f, 600, 800, false);
    for k in 0..100 {
        let mut l = ldv[300 + k];
        l.device_t_us -= 2_000_000;
        f.push_ldv(&l, l.t_ns);
        while f.pop_output().is_some() {}
    }
    let s = f.report(counts(800), counts(400), 1.0, 5, 0);
    assert_ne!(s.alarms & alarms::CLOCK_MISMATCH, 0, "late {}", s.late);
    // Back on time: cleared; the shell's own alarm bits pass through.
    feed(&mut f, 800, 1000);
    let s = f.report(
        counts(1000),
        counts(500),
        1.0,
        6,
        alarms::CALIBRATION_FILE_BAD,
    );
    assert_eq!(
        s.alarms & (alarms::CLOCK_MISMATCH | alarms::INPUT_DROPPED),
        0,
        "{:#x}",
        s.alarms
    );
    assert_ne!(s.alarms & alarms::CALIBRATION_FILE_BAD, 0);
}
