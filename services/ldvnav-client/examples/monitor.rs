//! Example onboard app: once a second for N seconds (default 10) prints the
//! sensor rates and losses, fusiond's position, heading and alarms, and the
//! current LDV calibration.
//! `cargo run -p ldvnav-client --example monitor -- 10`
use ldvnav_client::Client;
use ldvnav_types::{CalibrationMsg, FusionStatus, ImuSample, LdvSample, NavStateMsg};
use std::time::{Duration, Instant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let secs: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let client = Client::new("monitor")?;
    let mut imu = client.subscribe::<ImuSample>()?;
    let mut ldv = client.subscribe::<LdvSample>()?;
    let mut nav = client.subscribe::<NavStateMsg>()?;
    let mut cal = client.subscribe::<CalibrationMsg>()?;
    let mut status = client.subscribe::<FusionStatus>()?;
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(secs) {
        std::thread::sleep(Duration::from_secs(1));
        // Drain the last second; the rate is what arrived in it.
        let (a, b) = (imu.received(), ldv.received());
        imu.latest()?;
        let ll = ldv.latest()?;
        println!(
            "imu {:4} Hz (lost {}), ldv {:4} Hz (lost {}), speed {:?} m/s",
            imu.received() - a,
            imu.lost(),
            ldv.received() - b,
            ldv.lost(),
            ll.map(|s| s.speed_mps),
        );
        if let Some(n) = nav.latest()? {
            println!(
                "  nav phase {} lat {:.7} lon {:.7} deg h {:.2} m, heading {:.3} deg, sigma E/N {:.2}/{:.2} m",
                n.phase,
                n.lat_rad.to_degrees(),
                n.lon_rad.to_degrees(),
                n.h_m,
                (-n.euler_rad[2]).to_degrees().rem_euclid(360.0),
                n.sigma_pos_m[0],
                n.sigma_pos_m[1]
            );
        }
        if let Some(c) = cal.latest()? {
            println!(
                "  calibration dk {:+.6} phi_x {:+.4} phi_z {:+.4} deg, l_bg_y {:+.4} m (converged {:#010b})",
                c.values[2],
                c.values[0].to_degrees(),
                c.values[1].to_degrees(),
                c.values[4],
                c.converged_mask
            );
        }
        if let Some(s) = status.latest()? {
            println!(
                "  fusiond alarms {:#x}, updates {}, gated {}, mean NIS {:.2}",
                s.alarms, s.updates, s.gated, s.mean_nis
            );
        }
    }
    Ok(())
}
