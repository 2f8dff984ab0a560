//! The optimised filter equals the plain dense one: the structured
//! discretisation and propagation (eq. (F.8'), (L.11''), epochs together (L.11p)) and the O(N^2 M)
//! Joseph update (K.4v) give the same matrices as the dense reference
//! implementations, kept for this test, within 1e-9 relative over a
//! simulated drive (measured: far smaller; printed), the epochs propagated
//! together within 1e-8 (the discretisation over 20 ms instead of 5 ms).
use nalgebra::{SMatrix, SVector};
use nav_core::error_model::{self, ImuNoise, Mat15};
use nav_core::idx;
use nav_core::kf::{Gated, Kf};
use nav_core::ldv_filter::{LdvFilter, LdvFilterConfig};
use nav_core::mech::Strapdown;
use nav_core::NavState;
use nav_sim::{drives, simulate, SimConfig};
use rand::{Rng, SeedableRng};

fn rel(a: &SMatrix<f64, { idx::N }, { idx::N }>, b: &SMatrix<f64, { idx::N }, { idx::N }>) -> f64 {
    (a - b).norm() / b.norm()
}

#[test]
fn process_noise_is_diagonal() {
    let q = error_model::q_continuous(&ImuNoise::navigation_grade());
    assert_eq!(q, Mat15::from_diagonal(&q.diagonal()));
}

#[test]
fn structured_propagation_matches_dense_over_a_drive() {
    let rec = simulate(&drives::short_drive(5.0, 30.0), &SimConfig::paper(3));
    let t0 = &rec.truth[0];
    let mut sd = Strapdown::new(NavState {
        t_s: 0.0,
        q_nb: nalgebra::UnitQuaternion::from_matrix(&t0.c_nb),
        v_n: t0.v_b_n,
        pos: t0.pos_b,
    });
    // The filter's own process noise (with the bias drift of (F.7a)).
    let qc = error_model::q_continuous(&LdvFilterConfig::default().noise);
    // A realistic start: the alignment's SINS covariance and the prior.
    let mut p15 = Mat15::zeros();
    for (i, s) in [
        1e-4, 1e-4, 1e-3, 1e-2, 1e-2, 1e-2, 1e-7, 1e-7, 1.0, 1e-7, 1e-7, 1e-7, 1e-4, 1e-4, 1e-4,
    ]
    .iter()
    .enumerate()
    {
        p15[(i, i)] = s * s;
    }
    let mut dense = LdvFilter::new(&p15, LdvFilterConfig::default());
    // Flushed every epoch: each epoch propagated alone (L.11''); every
    // 101st: epochs propagated together (L.11p), up to 4 at once.
    let mut single = dense.clone();
    let mut paired = dense.clone();
    let (mut worst_phi, mut worst_single, mut worst_paired) = (0.0f64, 0.0f64, 0.0f64);
    let mut worst_diag = [0.0f64; idx::N];
    for (k, inc) in rec.imu.iter().enumerate() {
        let s = *sd.state();
        sd.update(inc);
        let f_n = s.c_nb() * inc.d_v_b / inc.dt_s;
        let f = error_model::f_matrix(&s.c_nb(), &s.v_n, &s.pos, &f_n);
        let (phi, qd) = error_model::discretise(&f, &qc, inc.dt_s);
        let f_top = error_model::f_top(&s.c_nb(), &s.v_n, &s.pos, &f_n);
        assert_eq!(f.fixed_rows::<{ idx::N_DYN }>(0), f_top);
        let g = error_model::transition(&f_top, inc.dt_s);
        let mut phi_s = Mat15::identity();
        let mut top = phi_s.fixed_rows_mut::<{ idx::N_DYN }>(0);
        top += g;
        worst_phi = worst_phi.max((phi_s - phi).norm() / phi.norm());
        dense.propagate_dense(&phi, &qd);
        single.propagate(&g, inc.dt_s);
        single.flush();
        paired.propagate(&g, inc.dt_s);
        let p_dense = *dense.covariance();
        worst_single = worst_single.max(rel(single.covariance(), &p_dense));
        if k % 101 == 100 {
            paired.flush();
            let p = paired.covariance();
            assert_eq!(*p, p.transpose(), "epoch {k}: not exactly symmetric");
            worst_paired = worst_paired.max(rel(p, &p_dense));
            for i in 0..idx::N {
                let d = (p[(i, i)] - p_dense[(i, i)]).abs() / p_dense[(i, i)].max(1e-300);
                worst_diag[i] = worst_diag[i].max(d);
            }
        }
    }
    println!(
        "{} epochs: worst relative difference Phi {worst_phi:.1e}; P epoch by epoch {worst_single:.1e}, together {worst_paired:.1e}",
        rec.imu.len()
    );
    println!(
        "worst relative difference of each variance, together: {:?}",
        worst_diag.map(|x| format!("{x:.1e}"))
    );
    assert!(worst_phi < 1e-12);
    // Epochs together differ by the trapezoid over the longer interval
    // (O(T^3) in the noise-driven growth of velocity and position), not
    // by rounding: measured 2.1e-9 in the vertical velocity's variance.
    assert!(worst_single < 1e-9 && worst_paired < 1e-8);
    assert!(worst_diag.iter().all(|&d| d < 1e-8));
}

#[test]
fn rank3_joseph_update_matches_dense_joseph() {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
    let mut worst = 0.0f64;
    for trial in 0..200 {
        let a = SMatrix::<f64, { idx::N }, { idx::N }>::from_fn(|_, _| rng.gen_range(-1.0..1.0));
        let scale =
            SVector::<f64, { idx::N }>::from_fn(|_, _| 10f64.powf(rng.gen_range(-6.0..0.0)));
        let p0 = SMatrix::<f64, { idx::N }, { idx::N }>::from_diagonal(&scale)
            * (a * a.transpose() + SMatrix::identity() * 1e-3)
            * SMatrix::<f64, { idx::N }, { idx::N }>::from_diagonal(&scale);
        let h = SMatrix::<f64, 3, { idx::N }>::from_fn(|_, _| rng.gen_range(-1.0..1.0));
        let r = SMatrix::<f64, 3, 3>::from_diagonal(&nalgebra::Vector3::from_fn(|_, _| {
            10f64.powf(rng.gen_range(-8.0..-2.0))
        }));
        let z = nalgebra::Vector3::from_fn(|_, _| rng.gen_range(-1e-3..1e-3));
        let mut dense = Kf::new(p0);
        let mut fast = Kf::new(p0);
        let d = dense.update(&z, &h, &r).expect("regular");
        let Gated::Updated(f) = fast.update_gated(&z, &h, &r, f64::INFINITY) else {
            panic!("trial {trial}: not updated")
        };
        let e = rel(&fast.p, &dense.p);
        worst = worst.max(e);
        assert!(e < 1e-9, "trial {trial}: P differs by {e:e}");
        assert!((f.dx - d.dx).norm() <= 1e-9 * d.dx.norm());
        assert!((f.nis - d.nis).abs() <= 1e-9 * d.nis.abs());
        assert_eq!(fast.p, fast.p.transpose());
    }
    println!("200 updates: worst relative difference of P {worst:.1e}");
}

#[test]
fn switched_off_states_are_skipped_without_changing_anything() {
    // The optional slip and pitch states off: P's last rows and columns are
    // zero. Working on the leading 23 states only gives the same matrices.
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(11);
    let lead = idx::SLIP;
    for _ in 0..50 {
        let a = SMatrix::<f64, { idx::N }, { idx::N }>::from_fn(|_, _| rng.gen_range(-1.0..1.0));
        let mut p0 = a * a.transpose() * 1e-3;
        for i in lead..idx::N {
            for j in 0..idx::N {
                p0[(i, j)] = 0.0;
                p0[(j, i)] = 0.0;
            }
        }
        let mut h = SMatrix::<f64, 3, { idx::N }>::from_fn(|_, _| rng.gen_range(-1.0..1.0));
        h.columns_mut(lead, idx::N - lead).fill(0.0);
        let r = SMatrix::<f64, 3, 3>::identity() * 1e-4;
        let z = nalgebra::Vector3::new(1e-3, -2e-3, 5e-4);
        let (mut full, mut part) = (Kf::new(p0), Kf::new(p0));
        let Gated::Updated(f) = full.update_gated(&z, &h, &r, f64::INFINITY) else {
            panic!("not updated")
        };
        let Gated::Updated(g) =
            part.update_gated_leading::<3, { idx::SLIP }>(&z, &h, &r, f64::INFINITY)
        else {
            panic!("not updated")
        };
        assert_eq!(full.p, part.p);
        assert_eq!(f.dx, g.dx);
        // Propagation over the leading states only.
        let g_dyn = error_model::Gdyn::from_fn(|_, _| rng.gen_range(-0.05..0.05));
        let qc = error_model::q_continuous(&ImuNoise::navigation_grade()).diagonal();
        let mut w = nav_core::propagate::PropWork::default();
        let (mut pf, mut pp) = (full.p, full.p);
        nav_core::propagate::propagate(&mut pf, &g_dyn, &qc, 0.005, idx::N, &mut w);
        nav_core::propagate::propagate(&mut pp, &g_dyn, &qc, 0.005, lead, &mut w);
        assert_eq!(pf, pp);
        assert!(pp.rows(lead, idx::N - lead).iter().all(|&x| x == 0.0));
    }
}

/// Reading the covariance (or any state) never changes later results: a
/// navigator read at every epoch ends bit-identical to one never read.
#[test]
fn reading_the_covariance_changes_nothing() {
    let rec = simulate(&drives::short_drive(60.0, 30.0), &SimConfig::paper(5));
    let mut quiet = nav_sim::replay::navigator(&rec, 60.0);
    let mut read = nav_sim::replay::navigator(&rec, 60.0);
    nav_sim::replay::replay(&rec, &mut quiet, |_, _| {});
    let mut trace = 0.0;
    let mut reads = 0u32;
    nav_sim::replay::replay(&rec, &mut read, |_, n| {
        if let Some(p) = n.covariance() {
            trace += p.trace();
            reads += 1;
        }
        let _ = n.state();
    });
    assert!(reads > 10_000 && trace.is_finite());
    let (a, b) = (quiet.state(), read.state());
    assert_eq!(format!("{a:?}"), format!("{b:?}"));
    assert_eq!(quiet.covariance().copied(), read.covariance().copied());
}

/// (L.22): the block-sparse coupling equals the dense `(I + B) P (I + B)^T`
/// and keeps P exactly symmetric.
#[test]
fn imu_coupling_matches_the_dense_product() {
    use nav_core::imu_scale::Coupling;
    use nav_core::propagate::{couple, PropWork};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(5);
    let mut worst = 0.0f64;
    for trial in 0..50 {
        let a = SMatrix::<f64, { idx::N }, { idx::N }>::from_fn(|_, _| rng.gen_range(-1.0..1.0));
        let p0 = a * a.transpose();
        let mut b = Coupling::zeros();
        for r in 0..6 {
            for k in 0..idx::N_IMU_SF {
                if (r < 3) == (k < 3) {
                    b[(r, k)] = rng.gen_range(-1e-3..1e-3);
                }
            }
        }
        let mut big = SMatrix::<f64, { idx::N }, { idx::N }>::identity();
        big.fixed_view_mut::<6, { idx::N_IMU_SF }>(0, idx::IMU_SF.start)
            .copy_from(&b);
        let want = big * p0 * big.transpose();
        let mut p = p0;
        couple(&mut p, &b, &mut PropWork::default());
        let e = rel(&p, &want);
        worst = worst.max(e);
        assert!(e < 1e-12, "trial {trial}: {e:e}");
        assert_eq!(p, p.transpose(), "trial {trial}: not symmetric");
    }
    println!("50 couplings: worst relative difference {worst:.1e}");
}
