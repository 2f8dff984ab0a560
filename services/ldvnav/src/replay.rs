//! Both drivers replaying one recorded drive on a common origin
//! (`--replay-origin-ns`, driver_common::ReplayPace): the IMU log and the LDV
//! capture play aligned with each other, and a driver restarted in the middle
//! (after a crash) resumes where the drive is instead of from its start.
use crate::pipeline::System;
use anyhow::Result;
use std::path::PathBuf;
use std::time::Duration;

/// Process names of the two drivers in a [`System`].
pub const IMU_DRIVER: &str = "imu-can-driver";
/// See [`IMU_DRIVER`].
pub const LDV_DRIVER: &str = "ldv-serial-driver";

/// One replay of a drive.
#[derive(Debug, Clone)]
pub struct DriveReplay {
    /// candump log of the IMU.
    pub candump: PathBuf,
    /// Serial capture of the LDV.
    pub capture: PathBuf,
    /// Multiple of real time.
    pub speed: f64,
    /// CLOCK_MONOTONIC ns at which the drive's t = 0 plays.
    pub origin_ns: u64,
    /// Extra arguments of the IMU driver (e.g. `--dbc-map FILE`).
    pub imu_args: Vec<String>,
    /// The speed driver: [`LDV_DRIVER`] (the serial LDV, replaying
    /// `capture`), or [`SPEED_DRIVER`] (the car's wheel speeds, replaying
    /// `capture` as a candump log); its process name is its binary's.
    pub speed_driver: &'static str,
    /// Extra arguments of the speed driver.
    pub speed_args: Vec<String>,
}

/// The CAN wheel-speed driver (docs/protocols/can-speed.md).
pub const SPEED_DRIVER: &str = "can-speed-driver";

impl DriveReplay {
    /// A replay whose drive time 0 plays `lead` from now (time for both
    /// drivers to start and connect).
    pub fn new(candump: PathBuf, capture: PathBuf, speed: f64, lead: Duration) -> Self {
        Self {
            candump,
            capture,
            speed,
            origin_ns: ldvnav_ipc::monotonic_ns() + lead.as_nanos() as u64,
            imu_args: Vec::new(),
            speed_driver: LDV_DRIVER,
            speed_args: Vec::new(),
        }
    }

    /// Drive time now, s (negative before the origin).
    pub fn drive_time_s(&self) -> f64 {
        self.drive_time_at(ldvnav_ipc::monotonic_ns())
    }

    /// Drive time at CLOCK_MONOTONIC `t_ns`, s.
    pub fn drive_time_at(&self, t_ns: u64) -> f64 {
        (t_ns as f64 - self.origin_ns as f64) * 1e-9 * self.speed
    }

    /// How long until drive time `t_s`.
    pub fn until(&self, t_s: f64) -> Duration {
        Duration::from_secs_f64(((t_s - self.drive_time_s()) / self.speed).max(0.0))
    }

    fn args(&self, file: &std::path::Path) -> Vec<String> {
        vec![
            "run".into(),
            "--replay".into(),
            file.to_string_lossy().into_owned(),
            "--speed".into(),
            format!("{}", self.speed),
            "--replay-origin-ns".into(),
            format!("{}", self.origin_ns),
        ]
    }

    /// Start (or restart) the IMU driver.
    pub fn spawn_imu(&self, sys: &mut System) -> Result<()> {
        let mut args = self.args(&self.candump);
        args.extend(self.imu_args.iter().cloned());
        sys.spawn(IMU_DRIVER, IMU_DRIVER, &args, false)
    }

    /// Start (or restart) the LDV driver (or the speed driver in its place).
    pub fn spawn_ldv(&self, sys: &mut System) -> Result<()> {
        let mut args = self.args(&self.capture);
        if self.speed_driver != LDV_DRIVER {
            args.remove(0); // the speed driver has no subcommand
        }
        args.extend(self.speed_args.iter().cloned());
        sys.spawn(self.speed_driver, self.speed_driver, &args, false)
    }

    /// Start both drivers.
    pub fn spawn(&self, sys: &mut System) -> Result<()> {
        self.spawn_imu(sys)?;
        self.spawn_ldv(sys)
    }
}

/// A system of this build's binaries under `dir` with its own iceoryx2
/// prefix (`tag` + this process id), and `rec` encoded for its drivers:
/// the start of every bench binary. Returns the system, the candump log
/// and the serial capture.
pub fn bench_system(
    dir: &std::path::Path,
    tag: &str,
    rec: &nav_sim::Recording,
) -> Result<(System, PathBuf, PathBuf)> {
    let prefix = format!("{tag}{}_", std::process::id());
    let sys = System::new(crate::pipeline::Bins::locate()?, &dir.join("p"), &prefix)?;
    let (cd, cap) = encode_recording(dir, rec)?;
    Ok((sys, cd, cap))
}

/// Write a simulated recording as the project's CSV files in `dir` and turn
/// them into the wire formats with the drivers' codecs (`crate::encode`):
/// returns the candump log and the serial capture.
pub fn encode_recording(
    dir: &std::path::Path,
    rec: &nav_sim::Recording,
) -> Result<(PathBuf, PathBuf)> {
    let (imu_csv, ldv_csv) = (dir.join("imu.csv"), dir.join("ldv.csv"));
    nav_io::write_imu_csv(&imu_csv, &rec.imu)?;
    let rows: Vec<nav_io::LdvRow> = rec
        .ldv
        .iter()
        .map(|l| nav_io::LdvRow {
            t_s: l.t_s,
            speed_mps: l.speed_mps,
        })
        .collect();
    nav_io::write_ldv_csv(&ldv_csv, &rows)?;
    let (cd, cap) = (dir.join("imu.log"), dir.join("ldv.ldvcap"));
    crate::encode::imu_to_candump(&imu_csv, &cd, &Default::default())?;
    crate::encode::ldv_to_capture(&ldv_csv, &cap, 460_800)?;
    Ok((cd, cap))
}

/// Wall time a replay's subscriber buffers ride out, s.
const REPLAY_STALL_S: f64 = 0.5;

/// Subscriber buffer for a replay at `speed` of an IMU at `imu_hz`: at
/// least the live default, enough for [`REPLAY_STALL_S`] of wall time.
pub fn replay_buffer(speed: f64, imu_hz: f64) -> usize {
    let want = (REPLAY_STALL_S * imu_hz * speed).ceil() as usize;
    want.clamp(
        ldvnav_ipc::SUBSCRIBER_BUFFER,
        *ldvnav_ipc::BUFFER_RANGE.end(),
    )
}
