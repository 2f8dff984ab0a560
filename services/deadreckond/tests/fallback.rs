//! fusiond stopped for 30 s mid-drive: deadreckond falls back to the raw LDV
//! readings with the last calibration fusiond published, flags it, and goes
//! back to fusiond's velocity once the restarted fusiond navigates again (at
//! the next stop). Without the fallback the last speed is held: the error
//! grows with every change of speed, and the car "drives on" through the stop.
use deadreckond::DrService;
use fusiond::config::FusionConfig;
use fusiond::engine::{Fusion, Out};
use ldvnav_types::{dr_flags, DrMsg, ImuSample, LdvSample};
use nav_sim::{drives, simulate, Recording, SimConfig};

#[path = "../../fusiond/tests/common/mod.rs"]
mod common;

const T0_US: u64 = 5_000_000;
/// fusiond stops, and is started again, at these drive times, s.
const STOP_S: f64 = 120.0;
const RESTART_S: f64 = 150.0;

fn config() -> FusionConfig {
    FusionConfig::at_site(28.2, 112.9, 50.0, 30.0)
}

/// Horizontal distance between a DR output and the truth, m.
fn error_m(rec: &Recording, k: usize, m: &DrMsg) -> f64 {
    let t = &rec.truth[k + 1].pos_b;
    let r = 6_378_137.0;
    let dn = (m.lat_rad - t.lat_rad) * r;
    let de = (m.lon_rad - t.lon_rad) * r * t.lat_rad.cos();
    dn.hypot(de)
}

/// Per IMU epoch: (drive time s, error m, flags), for a DR service fed by a
/// fusiond that is down in [STOP_S, RESTART_S) when `outage`.
fn run(
    rec: &Recording,
    imu: &[ImuSample],
    ldv: &[LdvSample],
    mut dr: DrService,
    outage: bool,
) -> Vec<(f64, f64, u32)> {
    let t_of = |dev_us: u64| (dev_us - T0_US) as f64 * 1e-6;
    let mut ev: Vec<(u64, Option<usize>, Option<usize>)> = (0..imu.len())
        .map(|k| (imu[k].device_t_us, Some(k), None))
        .chain((0..ldv.len()).map(|k| (ldv[k].device_t_us + 200, None, Some(k))))
        .collect();
    ev.sort();
    let cfg = config();
    let mut first = Some(Fusion::new(&cfg, None).unwrap());
    let mut second: Option<Fusion> = None;
    let mut out = Vec::with_capacity(imu.len());
    for (arr, i, l) in ev {
        let t = t_of(arr);
        if outage && t >= STOP_S && first.is_some() {
            first = None; // stopped
        }
        if outage && t >= RESTART_S && second.is_none() {
            second = Some(Fusion::new(&cfg, None).unwrap()); // started again
        }
        let now = arr * 1000;
        for f in first.iter_mut().chain(second.iter_mut()) {
            if let Some(k) = i {
                f.push_imu(&imu[k], now);
            }
            if let Some(k) = l {
                f.push_ldv(&ldv[k], now);
            }
            while let Some(o) = f.pop_output() {
                match o {
                    Out::Nav(n) => dr.push_nav(&n),
                    Out::Velocity(v) => dr.push_velocity(&v),
                    Out::Calibration(c) => dr.push_calibration(&c),
                }
            }
        }
        if let Some(k) = l {
            dr.push_raw_ldv(&ldv[k]);
        }
        if let Some(k) = i {
            if let Some(m) = dr.push_imu(&imu[k], 500_000) {
                out.push((t, error_m(rec, k, &m), m.flags));
            }
        }
    }
    // deadreckond compensates with the model fusiond's calibration messages name.
    assert_eq!(dr.options(), cfg.navigator().unwrap().ldv.meas);
    out
}

fn error_at(run: &[(f64, f64, u32)], t: f64) -> f64 {
    run.iter().find(|r| r.0 >= t).map(|r| r.1).unwrap()
}

#[test]
fn dead_reckoning_rides_out_a_stopped_fusiond_on_the_raw_ldv() {
    // 60 s static, then twice the short drive's manoeuvres with a 60 s stop after each.
    let rec = simulate(
        &drives::stops_drive(60.0, 60.0, 2, 30.0),
        &SimConfig::paper(3),
    );
    let (imu, ldv) = common::samples(&rec, T0_US);
    // Started with the paper model's options: the messages must switch it.
    let opt = nav_core::preset::FilterModel::Paper.config().meas;
    let normal = run(&rec, &imu, &ldv, DrService::new(opt), false);
    let with = run(&rec, &imu, &ldv, DrService::new(opt), true);
    let without = run(
        &rec,
        &imu,
        &ldv,
        DrService::new(opt).without_raw_fallback(),
        true,
    );
    let growth = |r: &[(f64, f64, u32)], t: f64| error_at(r, t) - error_at(r, STOP_S);
    let end = rec.truth.last().unwrap().t_s - 1.0;
    // The next stop after the restart, where the new fusiond aligns.
    let stop = rec
        .truth
        .iter()
        .find(|x| x.t_s > RESTART_S && x.speed_mps.abs() < 1e-3)
        .unwrap()
        .t_s;
    for (name, r) in [
        ("fusiond throughout", &normal),
        ("raw LDV fallback", &with),
        ("last speed held", &without),
    ] {
        println!(
            "{name:20}: error when fusiond stops {:.2} m; growth by the restart (+30 s) {:+.2} m, by the next stop ({stop:.0} s) {:+.2} m, by the end {:+.2} m",
            error_at(r, STOP_S),
            growth(r, RESTART_S),
            growth(r, stop),
            growth(r, end)
        );
    }
    // fusiond is down for 30 s, but its velocity is missing until the
    // restarted fusiond has aligned at the next stop (60 s long). Without
    // the fallback the held speed drives on through that stop (the test can
    // fail)...
    assert!(growth(&without, stop + 20.0) > 50.0);
    assert!(growth(&without, end) > 50.0);
    // ...with it, the reckoning stays within 1 m of the one on fusiond's velocity.
    for t in [RESTART_S, stop, stop + 20.0, end] {
        assert!(growth(&with, t) < growth(&normal, t) + 1.0, "at {t} s");
    }
    // Flags: on the raw readings from 0.5 s after fusiond stopped until the
    // restarted fusiond's velocity came back (after its alignment at the stop).
    let raw = |r: &[(f64, f64, u32)], t: f64| {
        r.iter().find(|x| x.0 >= t).unwrap().2 & dr_flags::RAW_LDV != 0
    };
    assert!(!raw(&with, STOP_S - 1.0));
    assert!(raw(&with, STOP_S + 0.6) && raw(&with, RESTART_S + 10.0));
    let back = with
        .iter()
        .find(|x| x.0 > RESTART_S && x.2 & dr_flags::RAW_LDV == 0)
        .map(|x| x.0)
        .expect("back on fusiond's velocity");
    println!("back on fusiond's velocity at {back:.1} s");
    assert!(
        back > stop + 25.0 && back < stop + 60.0,
        "{back} (stop at {stop})"
    );
    assert!(with
        .iter()
        .filter(|x| x.0 > back)
        .all(|x| x.2 & dr_flags::RAW_LDV == 0));
    assert!(without.iter().all(|x| x.2 & dr_flags::RAW_LDV == 0));
    assert!(normal
        .iter()
        .filter(|x| x.0 > 61.0)
        .all(|x| x.2 & (dr_flags::RAW_LDV | dr_flags::VELOCITY_STALE) == 0));
}
