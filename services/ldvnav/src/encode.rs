//! The simulator's CSV files (docs/formats.md) in the drivers' wire formats
//! (docs/protocols/), with the drivers' own codecs: the IMU as a candump log
//! of the CAN protocol, the LDV as a serial capture. What the demo, the
//! whole-system tests and the systemd tier replay through the drivers.
use anyhow::{Context, Result};
use imu_can::{CanIds, ImuRecord};
use ldv_serial::capture::CaptureWriter;
use ldv_serial::proto::status;
use ldv_serial::LdvFrame;
use std::io::Write;
use std::path::Path;

/// candump log options.
#[derive(Debug, Clone)]
pub struct CandumpOptions {
    /// One CAN FD frame per sample instead of five classic frames.
    pub fd: bool,
    /// Interface name written into the log.
    pub iface: String,
    /// Log time of the simulator's t = 0, whole seconds (the drivers' replay
    /// origin plays the recording's first second at the origin).
    pub t0_s: u64,
}

impl Default for CandumpOptions {
    fn default() -> Self {
        Self {
            fd: false,
            iface: "can0".into(),
            t0_s: 1_700_000_000,
        }
    }
}

/// Write the IMU CSV `imu_csv` as a candump log `out`; returns the samples written.
pub fn imu_to_candump(imu_csv: &Path, out: &Path, o: &CandumpOptions) -> Result<usize> {
    let imu = nav_io::read_imu(imu_csv, nav_io::ImuFormat::Csv)?;
    let f = std::fs::File::create(out).with_context(|| format!("creating {}", out.display()))?;
    let mut w = std::io::BufWriter::new(f);
    let ids = CanIds::default();
    for (k, s) in imu.iter().enumerate() {
        let t_us = o.t0_s * 1_000_000 + (s.t_s * 1e6).round() as u64;
        let d = |v: &nav_core::Vec3| [v[0], v[1], v[2]];
        // The device's 32-bit µs clock and 16-bit counter wrap as on the IMU.
        let rec = ImuRecord::from_si(
            k as u16,
            (s.t_s * 1e6).round() as u64 as u32,
            0,
            d(&s.d_theta_b),
            d(&s.d_v_b),
        );
        imu_can::candump::write_record(&mut w, t_us, &o.iface, &ids, &rec, o.fd)?;
    }
    w.flush()?;
    Ok(imu.len())
}

/// Write the IMU CSV `imu_csv` as a candump log `out` of the vendor IMU that
/// the DBC mapping `map` describes (docs/protocols/dbc-imu.md), with the
/// driver's own DBC codec; returns the samples written. Fails when a value
/// does not fit its signal (a DBC too coarse for the drive).
pub fn imu_to_candump_dbc(
    imu_csv: &Path,
    out: &Path,
    map: &Path,
    o: &CandumpOptions,
) -> Result<usize> {
    let codec = imu_can::DbcImuCodec::open(map)?;
    let imu = nav_io::read_imu(imu_csv, nav_io::ImuFormat::Csv)?;
    let f = std::fs::File::create(out).with_context(|| format!("creating {}", out.display()))?;
    let mut w = std::io::BufWriter::new(f);
    for (k, s) in imu.iter().enumerate() {
        let t_us = (s.t_s * 1e6).round() as u64;
        let sample = ldvnav_types::ImuSample {
            schema: ldvnav_types::SCHEMA_VERSION,
            flags: ldvnav_types::imu_flags::VALID,
            seq: k as u64,
            t_ns: 0,
            device_t_us: t_us,
            device_counter: k as u32,
            reserved: 0,
            dt_s: 0.0,
            d_theta_rad: [s.d_theta_b[0], s.d_theta_b[1], s.d_theta_b[2]],
            d_v_mps: [s.d_v_b[0], s.d_v_b[1], s.d_v_b[2]],
        };
        let (frames, clamped) = codec.encode(&sample, k as u64, t_us);
        if !clamped.is_empty() {
            anyhow::bail!(
                "sample {k} (t = {:.3} s): axes {clamped:?} do not fit their DBC signals",
                s.t_s
            );
        }
        for (i, (id, data)) in frames.iter().enumerate() {
            let log_t = o.t0_s * 1_000_000 + t_us + 20 * i as u64;
            imu_can::candump::write_line(&mut w, log_t, &o.iface, *id, data, false)?;
        }
    }
    w.flush()?;
    Ok(imu.len())
}

/// Write the LDV CSV `ldv_csv` as the car's wheel-speed frames of the
/// mapping `map` (docs/protocols/can-speed.md) in a candump log `out`, at
/// most `rate_hz`: with two signals (the rear wheels) the left and right
/// wheel at `v -/+ r b / 2` for the yaw rate r of `imu_csv` and the track
/// `track_m`, whose mean is the reading. Returns the readings written.
pub fn speed_to_candump(
    ldv_csv: &Path,
    imu_csv: &Path,
    out: &Path,
    map: &Path,
    rate_hz: f64,
    track_m: f64,
    o: &CandumpOptions,
) -> Result<usize> {
    let codec = can_speed::SpeedCodec::open(map)?;
    let rows = nav_io::read_ldv_csv(ldv_csv)?;
    let imu = nav_io::read_imu(imu_csv, nav_io::ImuFormat::Csv)?;
    let f = std::fs::File::create(out).with_context(|| format!("creating {}", out.display()))?;
    let mut w = std::io::BufWriter::new(f);
    let (mut n, mut next_t) = (0usize, f64::NEG_INFINITY);
    for r in &rows {
        if r.t_s < next_t {
            continue;
        }
        next_t = r.t_s + 1.0 / rate_hz - 1e-6;
        // Yaw rate at the reading, from the IMU's increments (up axis).
        let k = imu
            .partition_point(|s| s.t_s < r.t_s)
            .min(imu.len().saturating_sub(1));
        let yaw_rate = imu.get(k).map_or(0.0, |s| {
            let dt = if k > 0 { s.t_s - imu[k - 1].t_s } else { 0.005 };
            s.d_theta_b[2] / dt.max(1e-6)
        });
        let half = 0.5 * yaw_rate * track_m;
        let (id, data) = codec.encode(&[r.speed_mps - half, r.speed_mps + half], n as u64, 8);
        let t_us = o.t0_s * 1_000_000 + (r.t_s * 1e6).round() as u64;
        imu_can::candump::write_line(&mut w, t_us, &o.iface, id, &data, false)?;
        n += 1;
    }
    w.flush()?;
    Ok(n)
}

/// Write the LDV CSV `ldv_csv` as a serial capture `out` at `baud` (it sets
/// when each frame is complete on the wire); returns the frames written.
pub fn ldv_to_capture(ldv_csv: &Path, out: &Path, baud: u32) -> Result<usize> {
    let rows = nav_io::read_ldv_csv(ldv_csv)?;
    let f = std::fs::File::create(out).with_context(|| format!("creating {}", out.display()))?;
    let mut w = CaptureWriter::new(std::io::BufWriter::new(f))?;
    // A frame arrives complete after its 17 bytes x 10 bits on the wire.
    let wire_ns = (17.0 * 10.0 / f64::from(baud) * 1e9) as u64;
    for (k, r) in rows.iter().enumerate() {
        let st = if r.speed_mps.abs() > 0.0 {
            status::VALID
        } else {
            status::VALID | status::LOW_SIGNAL
        };
        let fr = LdvFrame::from_si(
            k as u16,
            r.speed_mps,
            (r.t_s * 1e6).round() as u64 as u32,
            st,
        );
        w.chunk((r.t_s * 1e9).round() as u64 + wire_ns, &fr.to_bytes())?;
    }
    w.finish()?;
    Ok(rows.len())
}
