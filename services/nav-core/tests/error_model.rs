//! The 15-state error model checked three ways: (a1) element by element
//! against the PSINS blocks as written in the navigation-core issue, (a2)
//! against central finite differences of the nonlinear continuous error
//! dynamics, (b) by propagating injected errors through the nonlinear
//! mechanisation and the linear model side by side for minutes.
use nalgebra::{SMatrix, SVector, UnitQuaternion};
use nav_core::error_model::{self, Mat15};
use nav_core::idx::{self, at};
use nav_core::mech::Strapdown;
use nav_core::rotation::{mat_to_rotvec, rotvec_to_mat, skew, vee};
use nav_core::{earth, Geodetic, Mat3, NavState, Vec3};
use nav_sim::{drives, simulate, ImuErrors, SimConfig};

type V15 = SVector<f64, 15>;

struct Point {
    c_nb: Mat3,
    v_n: Vec3,
    pos: Geodetic,
    w_ib_b: Vec3,
    f_b: Vec3,
}

fn point() -> Point {
    Point {
        c_nb: nav_core::rotation::c_nb_from_euler(&nav_core::rotation::Euler::from_deg(
            2.0, -3.0, 40.0,
        )),
        v_n: Vec3::new(-9.0, 12.0, 0.8),
        pos: Geodetic::from_deg(28.2, 112.9, 300.0),
        w_ib_b: Vec3::new(0.01, -0.02, 0.25),
        f_b: Vec3::new(1.5, -0.7, 9.9),
    }
}

/// PSINS blocks, written out literally (issue text), as an independent oracle.
fn psins_f(p: &Point) -> Mat15 {
    let r = earth::radii(p.pos.lat_rad);
    let (rmh, rnh) = (r.rm + p.pos.h_m, r.rn + p.pos.h_m);
    let (sl, cl) = p.pos.lat_rad.sin_cos();
    let (tl, secl) = (sl / cl, 1.0 / cl);
    let (ve, vn) = (p.v_n[0], p.v_n[1]);
    let wie = earth::W_IE;
    let w_ie = Vec3::new(0.0, wie * cl, wie * sl);
    let w_en = Vec3::new(-vn / rmh, ve / rnh, ve * tl / rnh);
    let w_in = w_ie + w_en;
    let f_n = p.c_nb * p.f_b;
    let maa = -skew(&w_in);
    let mav = Mat3::new(
        0.0,
        -1.0 / rmh,
        0.0,
        1.0 / rnh,
        0.0,
        0.0,
        tl / rnh,
        0.0,
        0.0,
    );
    let mp1 = Mat3::new(0.0, 0.0, 0.0, -wie * sl, 0.0, 0.0, wie * cl, 0.0, 0.0);
    let mp2 = Mat3::new(
        0.0,
        0.0,
        vn / rmh.powi(2),
        0.0,
        0.0,
        -ve / rnh.powi(2),
        ve * secl * secl / rnh,
        0.0,
        -ve * tl / rnh.powi(2),
    );
    let map = mp1 + mp2;
    let mva = skew(&f_n);
    let mvv = skew(&p.v_n) * mav - skew(&(2.0 * w_ie + w_en));
    let mut mvp = skew(&p.v_n) * (2.0 * mp1 + mp2);
    // gravity terms: g_n = [0, 0, -g(L, h)]
    let (dgdl, dgdh) = earth::gravity_partials(p.pos.lat_rad, p.pos.h_m);
    mvp[(2, 0)] -= dgdl;
    mvp[(2, 2)] -= dgdh;
    let mpv = Mat3::new(0.0, 1.0 / rmh, 0.0, secl / rnh, 0.0, 0.0, 0.0, 0.0, 1.0);
    let mpp = Mat3::new(
        0.0,
        0.0,
        -vn / rmh.powi(2),
        ve * tl * secl / rnh,
        0.0,
        -ve * secl / rnh.powi(2),
        0.0,
        0.0,
        0.0,
    );
    let mut f = Mat15::zeros();
    let blocks = [
        (0, 0, maa),
        (0, 3, mav),
        (0, 6, map),
        (0, 9, -p.c_nb),
        (3, 0, mva),
        (3, 3, mvv),
        (3, 6, mvp),
        (3, 12, p.c_nb),
        (6, 3, mpv),
        (6, 6, mpp),
    ];
    for (r0, c0, b) in blocks {
        f.fixed_view_mut::<3, 3>(r0, c0).copy_from(&b);
    }
    f
}

#[test]
fn f_matches_psins_blocks() {
    let p = point();
    let f = error_model::f_matrix(&p.c_nb, &p.v_n, &p.pos, &(p.c_nb * p.f_b));
    let o = psins_f(&p);
    for i in 0..15 {
        for j in 0..15 {
            let tol = 1e-12 * o[(i, j)].abs().max(1e-12);
            assert!(
                (f[(i, j)] - o[(i, j)]).abs() <= tol,
                "F[{i},{j}] = {} vs PSINS {}",
                f[(i, j)],
                o[(i, j)]
            );
        }
    }
}

/// Time derivative of the error state for a perturbation `dx` of the true
/// state and sensors, from the exact nonlinear continuous equations:
/// `c' = exp(-[phi x]) c`, `v' = v + dv`, `p' = p + dp`, `w' = w + eps`, `f' = f + nabla`.
fn err_rate(p: &Point, dx: &V15) -> V15 {
    let phi: Vec3 = dx.fixed_rows::<3>(at(idx::PHI)).into_owned();
    let c1 = rotvec_to_mat(&-phi) * p.c_nb;
    let v1 = p.v_n + dx.fixed_rows::<3>(at(idx::VEL));
    let p1 = Geodetic::from_vec(&(p.pos.as_vec() + dx.fixed_rows::<3>(at(idx::POS))));
    let w1 = p.w_ib_b + dx.fixed_rows::<3>(at(idx::BG));
    let f1 = p.f_b + dx.fixed_rows::<3>(at(idx::BA));
    let dyn_ = |c: &Mat3, v: &Vec3, pos: &Geodetic, w: &Vec3, f: &Vec3| {
        let w_ie = earth::w_ie_n(pos.lat_rad);
        let w_en = earth::w_en_n(pos, v);
        let c_dot = c * skew(w) - skew(&(w_ie + w_en)) * c;
        let v_dot = c * f - (2.0 * w_ie + w_en).cross(v) + earth::g_n(pos);
        (c_dot, v_dot, earth::pos_rate(pos, v))
    };
    let (c0d, v0d, p0d) = dyn_(&p.c_nb, &p.v_n, &p.pos, &p.w_ib_b, &p.f_b);
    let (c1d, v1d, p1d) = dyn_(&c1, &v1, &p1, &w1, &f1);
    // E = c' c^T = exp(-[phi x]); dE/dt = -[phi_dot x] + O(|phi| |phi_dot|).
    let e_dot = c1d * p.c_nb.transpose() + c1 * c0d.transpose();
    let mut out = V15::zeros();
    out.fixed_rows_mut::<3>(at(idx::PHI))
        .copy_from(&(-vee(&e_dot)));
    out.fixed_rows_mut::<3>(at(idx::VEL))
        .copy_from(&(v1d - v0d));
    out.fixed_rows_mut::<3>(at(idx::POS))
        .copy_from(&(p1d - p0d));
    out
}

#[test]
fn f_matches_finite_differences_of_nonlinear_dynamics() {
    let p = point();
    let f = error_model::f_matrix(&p.c_nb, &p.v_n, &p.pos, &(p.c_nb * p.f_b));
    let steps = [
        1e-6, 1e-6, 1e-6, 1e-4, 1e-4, 1e-4, 1e-8, 1e-8, 1.0, 1e-8, 1e-8, 1e-8, 1e-5, 1e-5, 1e-5,
    ];
    let mut j_fd = Mat15::zeros();
    for (j, &h) in steps.iter().enumerate() {
        let mut e = V15::zeros();
        e[j] = h;
        let col = (err_rate(&p, &e) - err_rate(&p, &-e)) / (2.0 * h);
        j_fd.set_column(j, &col);
    }
    // Per 3x3 block. PSINS drops dRM/dL and dRN/dL: that shows in the blocks of
    // the position column (rows phi, dv, dp), measured below; elsewhere the
    // linear model is exact to finite-difference precision.
    let names = ["phi", "dv", "dp", "eps", "nabla"];
    for bi in 0..5 {
        for bj in 0..5 {
            let a = f.fixed_view::<3, 3>(3 * bi, 3 * bj).into_owned();
            let b = j_fd.fixed_view::<3, 3>(3 * bi, 3 * bj).into_owned();
            let scale = b.norm().max(a.norm());
            let rel = if scale > 0.0 {
                (a - b).norm() / scale
            } else {
                0.0
            };
            // dp/dp: the dropped dRN/dL is 0.5 % of vE tanL secL / RNh and the
            // dropped dRM/dL term (vN RM'/RMh^2) is an element PSINS sets to 0.
            let tol = match (bi, bj) {
                (2, 2) => 3e-2,
                (_, 2) if bi < 2 => 1e-3,
                _ => 5e-6,
            };
            println!(
                "block d{}/d{}: |F| = {:.3e}, rel. diff {:.2e} (tol {:.0e})",
                names[bi], names[bj], scale, rel, tol
            );
            assert!(
                rel <= tol,
                "block {}/{}: F {a:?} vs FD {b:?}",
                names[bi],
                names[bj]
            );
        }
    }
}

#[test]
fn discretisation_matches_matrix_exponential() {
    let p = point();
    let f = error_model::f_matrix(&p.c_nb, &p.v_n, &p.pos, &(p.c_nb * p.f_b));
    let dt = 0.005;
    let (phi, _) = error_model::discretise(&f, &Mat15::zeros(), dt);
    // exp(F dt) by a long Taylor series.
    let mut term = Mat15::identity();
    let mut ex = Mat15::identity();
    for k in 1..20 {
        term = term * f * dt / k as f64;
        ex += term;
    }
    // Second order: what is left is the third-order Taylor term.
    let third = (f * dt) * (f * dt) * (f * dt) / 6.0;
    let diff = (phi - ex).norm();
    println!(
        "|Phi - exp(F dt)| = {diff:.3e}, |(F dt)^3/6| = {:.3e}, relative to |exp| {:.2e}",
        third.norm(),
        diff / ex.norm()
    );
    assert!(
        diff <= 1.05 * third.norm() + 1e-15,
        "Phi is not second-order accurate: {diff} vs {}",
        third.norm()
    );
    assert!(diff / ex.norm() < 1e-7);
}

/// Nonlinear error between two navigation states, in the error-state layout.
fn nav_err(computed: &NavState, truth: &NavState) -> SVector<f64, 9> {
    let mut e = SVector::<f64, 9>::zeros();
    // c' = (I - [phi x]) c  =>  phi = -log(c' c^T)
    e.fixed_rows_mut::<3>(0)
        .copy_from(&(-mat_to_rotvec(&(computed.c_nb() * truth.c_nb().transpose()))));
    e.fixed_rows_mut::<3>(3)
        .copy_from(&(computed.v_n - truth.v_n));
    e.fixed_rows_mut::<3>(6)
        .copy_from(&(computed.pos.as_vec() - truth.pos.as_vec()));
    e
}

#[test]
fn linear_model_predicts_nonlinear_error_growth() {
    let mut cfg = SimConfig::paper(3);
    cfg.imu = ImuErrors::none();
    let rec = simulate(&drives::short_drive(60.0, 30.0), &cfg);
    let t0 = &rec.truth[0];
    let s0 = NavState {
        t_s: 0.0,
        q_nb: UnitQuaternion::from_matrix(&t0.c_nb),
        v_n: t0.v_b_n,
        pos: t0.pos_b,
    };
    // Injected errors: 20" level / 60" heading, 2 cm/s, 1 m, 0.03 deg/h, 50 ug.
    let mut dx = V15::zeros();
    dx.fixed_rows_mut::<3>(at(idx::PHI))
        .copy_from(&Vec3::new(1e-4, -1e-4, 3e-4));
    dx.fixed_rows_mut::<3>(at(idx::VEL))
        .copy_from(&Vec3::new(0.02, -0.01, 0.005));
    let r = earth::radii(t0.pos_b.lat_rad);
    dx.fixed_rows_mut::<3>(at(idx::POS))
        .copy_from(&Vec3::new(1.0 / r.rm, -1.0 / r.rn, 0.5));
    let eps = 0.03f64.to_radians() / 3600.0;
    dx.fixed_rows_mut::<3>(at(idx::BG))
        .copy_from(&Vec3::new(eps, -eps, eps));
    let nab = 5e-5 * earth::G0;
    dx.fixed_rows_mut::<3>(at(idx::BA))
        .copy_from(&Vec3::new(nab, nab, -nab));
    let phi0: Vec3 = dx.fixed_rows::<3>(0).into_owned();
    let s1 = NavState {
        q_nb: UnitQuaternion::from_matrix(&(rotvec_to_mat(&-phi0) * t0.c_nb)),
        v_n: s0.v_n + dx.fixed_rows::<3>(3),
        pos: Geodetic::from_vec(&(s0.pos.as_vec() + dx.fixed_rows::<3>(6))),
        ..s0
    };
    let eps_b: Vec3 = dx.fixed_rows::<3>(at(idx::BG)).into_owned();
    let nab_b: Vec3 = dx.fixed_rows::<3>(at(idx::BA)).into_owned();
    let mut sd0 = Strapdown::new(s0);
    let mut sd1 = Strapdown::new(s1);
    let mut x_lin = dx;
    let mut worst = [0.0f64; 3];
    for (k, inc) in rec.imu.iter().enumerate() {
        let s = *sd0.state();
        let f_n = s.c_nb() * inc.d_v_b / inc.dt_s;
        let f = error_model::f_matrix(&s.c_nb(), &s.v_n, &s.pos, &f_n);
        let (phi, _) = error_model::discretise(&f, &Mat15::zeros(), inc.dt_s);
        x_lin = phi * x_lin;
        sd0.update(inc);
        let mut bad = *inc;
        bad.d_theta_b += eps_b * inc.dt_s;
        bad.d_v_b += nab_b * inc.dt_s;
        sd1.update(&bad);
        if (k + 1) % 2000 == 0 {
            let act = nav_err(sd1.state(), sd0.state());
            let lin = x_lin.fixed_rows::<9>(0).into_owned();
            for (b, w) in worst.iter_mut().enumerate() {
                let a = act.fixed_rows::<3>(3 * b).into_owned();
                let l = lin.fixed_rows::<3>(3 * b).into_owned();
                *w = w.max((a - l).norm() / a.norm());
            }
        }
    }
    let act = nav_err(sd1.state(), sd0.state());
    let lin = x_lin.fixed_rows::<9>(0).into_owned();
    let pos = sd0.state().pos;
    println!(
        "after {:.0} s: actual position error {:.3?} m, linear {:.3?} m; worst relative mismatch phi {:.2e}, dv {:.2e}, dp {:.2e}",
        rec.imu.len() as f64 / 200.0,
        earth::dpos_to_enu(&pos, &act.fixed_rows::<3>(6).into_owned()).as_slice(),
        earth::dpos_to_enu(&pos, &lin.fixed_rows::<3>(6).into_owned()).as_slice(),
        worst[0],
        worst[1],
        worst[2]
    );
    for (name, w) in ["phi", "dv", "dp"].iter().zip(worst) {
        assert!(
            w < 0.01,
            "{name}: linear model off by {:.2} % of the actual error",
            100.0 * w
        );
    }
    let _ = SMatrix::<f64, 1, 1>::zeros();
}
