use nav_core::calib::LdvCalibration;
use nav_core::ldv_filter::LdvFilterConfig;
use nav_core::ldv_meas::{measure, MeasInput};
use nav_sim::{drives, simulate, SimConfig};
fn main() {
    let mut cfg = SimConfig::paper(1);
    cfg.imu = nav_sim::ImuErrors::none(); cfg.ldv.noise_frac = 0.0;
    let rec = simulate(&drives::paper_drive(30.0), &cfg);
    let cal = LdvCalibration { dk: cfg.ldv.dk, phi_x: cfg.ldv.phi_x, phi_z: cfg.ldv.phi_z, l_bg_m: cfg.l_bg_m, l_mg_x: cfg.l_mg_m[0], l_mg_z: cfg.l_mg_m[2], slip: 0.0 };
    let lc = LdvFilterConfig::default();
    let mut maxz = [0.0f64; 3]; let mut sum = [0.0f64;3]; let mut n = 0;
    for l in &rec.ldv {
        let k = (l.t_s / 0.005).round() as usize;
        let tr = &rec.truth[k];
        if tr.speed_mps < 1.0 { continue; }
        let w_ie_n = nav_core::earth::w_ie_n(tr.pos_b.lat_rad);
        let c_mb = nav_core::rotation::c_mb_from_misalignment(cfg.ldv.phi_x, cfg.ldv.phi_z);
        let w_eb_b = c_mb.transpose() * tr.w_em_m;
        let m = measure(&MeasInput { c_nb: tr.c_nb, v_n: tr.v_b_n, w_eb_b, w_ie_n, reading_mps: l.speed_mps }, &cal, &lc.meas);
        let zm = m.c_nm.transpose() * m.z;
        for i in 0..3 { maxz[i] = maxz[i].max(zm[i].abs()); sum[i] += zm[i]; }
        n += 1;
        if n % 20000 == 0 { println!("t={:.1} zm={:?} v={:.2}", l.t_s, zm.as_slice(), tr.speed_mps); }
    }
    println!("max |z_m| {:?}, mean {:?}", maxz, sum.iter().map(|s| s / n as f64).collect::<Vec<_>>());
}
