//! Example onboard app: prints IMU and LDV rates, losses and the latest
//! values once a second for N seconds (default 10).
//! `cargo run -p ldvnav-client --example monitor -- 10`
use ldvnav_client::Client;
use ldvnav_types::{ImuSample, LdvSample};
use std::time::{Duration, Instant};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let secs: u64 = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(10);
    let client = Client::new("monitor")?;
    let mut imu = client.subscribe::<ImuSample>()?;
    let mut ldv = client.subscribe::<LdvSample>()?;
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(secs) {
        std::thread::sleep(Duration::from_secs(1));
        // Drain the last second; the rate is what arrived in it.
        let (a, b) = (imu.received(), ldv.received());
        let li = imu.latest()?;
        let ll = ldv.latest()?;
        println!(
            "imu {:4} Hz (lost {}), ldv {:4} Hz (lost {}), speed {:?} m/s, last imu seq {:?}",
            imu.received() - a,
            imu.lost(),
            ldv.received() - b,
            ldv.lost(),
            ll.map(|s| s.speed_mps),
            li.map(|s| s.seq)
        );
    }
    Ok(())
}
