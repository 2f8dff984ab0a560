//! Mechanisation cost per IMU epoch (strapdown only, and strapdown plus the
//! 15-state covariance propagation), on increments from the simulator.
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use nav_core::mech::Strapdown;
use nav_core::{error_model, NavState};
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
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
