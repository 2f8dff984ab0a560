//! Cost per IMU epoch on increments from the simulator: strapdown only,
//! strapdown plus the dense 15-state covariance propagation, the whole
//! navigator on a short drive, and the navigation phase of the one-hour drive.
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use nav_core::mech::Strapdown;
use nav_core::{error_model, NavState};
use nav_sim::replay::{ldv_samples, navigator, push_epoch};
use nav_sim::{drives, simulate, SimConfig};

fn bench(c: &mut Criterion) {
    let rec = simulate(&drives::short_drive(5.0, 30.0), &SimConfig::paper(1));
    let t0 = &rec.truth[0];
    let s0 = NavState {
        t_s: 0.0,
        q_nb: nalgebra::UnitQuaternion::from_matrix(&t0.c_nb),
        v_n: t0.v_b_n,
        pos: t0.pos_b,
    };
    let n = rec.imu.len();
    let mut g = c.benchmark_group("imu_epoch");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("strapdown", |b| {
        b.iter(|| {
            let mut sd = Strapdown::new(s0);
            for inc in &rec.imu {
                sd.update(black_box(inc));
            }
            black_box(sd.state().pos)
        })
    });
    let qc = error_model::q_continuous(&error_model::ImuNoise::navigation_grade());
    g.bench_function("strapdown+P15", |b| {
        b.iter(|| {
            let mut sd = Strapdown::new(s0);
            let mut p = error_model::Mat15::identity();
            for inc in &rec.imu {
                let s = *sd.state();
                sd.update(black_box(inc));
                let f_n = s.c_nb() * inc.d_v_b / inc.dt_s;
                let f = error_model::f_matrix(&s.c_nb(), &s.v_n, &s.pos, &f_n);
                let (phi, qd) = error_model::discretise(&f, &qc, inc.dt_s);
                p = phi * p * phi.transpose() + qd;
            }
            black_box(p[(0, 0)])
        })
    });
    // The whole navigator: alignment (60 s) then SINS + 23-state calibration
    // filter with an LDV/NHC update at every LDV sample (100 Hz).
    let rec60 = simulate(&drives::short_drive(60.0, 30.0), &SimConfig::paper(1));
    let ldv60 = ldv_samples(&rec60);
    g.throughput(Throughput::Elements(rec60.imu.len() as u64));
    g.bench_function("navigator_23_state", |b| {
        b.iter(|| {
            let mut nav = navigator(&rec60, 60.0);
            let mut j = 0;
            for s in &rec60.imu {
                push_epoch(&mut nav, black_box(s), &ldv60, &mut j);
            }
            black_box(nav.state().cal.dk)
        })
    });
    g.finish();

    // The performance target: the navigation phase alone (SINS, 23-state
    // propagation, LDV/NHC update at 100 Hz, feedback) of the one-hour drive,
    // replayed from a clone of the aligned navigator (as the
    // `filter_throughput` example does).
    let rec_h = simulate(&drives::hour_drive(30.0), &SimConfig::paper(1));
    let ldv_h = ldv_samples(&rec_h);
    let mut aligned = navigator(&rec_h, 300.0);
    let (mut k0, mut j0) = (0, 0);
    while aligned.phase() != nav_core::Phase::Navigating {
        push_epoch(&mut aligned, &rec_h.imu[k0], &ldv_h, &mut j0);
        k0 += 1;
    }
    let mut g = c.benchmark_group("hour_drive");
    g.sample_size(10);
    g.throughput(Throughput::Elements((rec_h.imu.len() - k0) as u64));
    g.bench_function("navigation_phase", |b| {
        b.iter(|| {
            let mut nav = aligned.clone();
            let mut j = j0;
            for s in &rec_h.imu[k0..] {
                push_epoch(&mut nav, black_box(s), &ldv_h, &mut j);
            }
            black_box(nav.state().cal.dk)
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
