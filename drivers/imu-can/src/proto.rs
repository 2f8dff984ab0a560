//! The ldv-nav IMU CAN protocol (docs/protocols/imu-can.md, imu-can.dbc):
//! a 34-byte sample record carried in five classic CAN frames or one CAN FD
//! frame. Pure: no I/O, no allocation, never panics on any input.
use driver_common::crc::crc16_ccitt_false;

/// LSB of the angle increments, rad.
pub const DTHETA_LSB_RAD: f64 = 1e-10;
/// LSB of the velocity increments, m/s.
pub const DV_LSB_MPS: f64 = 1e-8;
/// Bytes of one sample record (payload + CRC).
pub const RECORD_LEN: usize = 34;
/// Classic CAN frames per sample.
pub const CLASSIC_FRAMES: usize = 5;
/// Payload bytes per classic frame (byte 0 is the counter byte).
pub const CLASSIC_CHUNK: usize = 7;
/// CAN FD frame length used (a valid FD DLC size).
pub const FD_LEN: usize = 48;

/// Device status bits.
pub mod status {
    /// Gyro or accelerometer fault.
    pub const SENSOR_FAULT: u16 = 1 << 0;
    /// Over-range on any axis.
    pub const OVER_RANGE: u16 = 1 << 1;
}

/// One decoded IMU sample (device units converted to SI).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ImuRecord {
    /// Device sample counter (16 bit, wraps).
    pub counter: u16,
    /// Device time, us (32 bit, wraps after 71.6 min).
    pub device_t_us: u32,
    /// Device status bits.
    pub status: u16,
    /// Raw angle increments (LSB [`DTHETA_LSB_RAD`]).
    pub d_theta_raw: [i32; 3],
    /// Raw velocity increments (LSB [`DV_LSB_MPS`]).
    pub d_v_raw: [i32; 3],
}

impl ImuRecord {
    /// From SI increments (rounded to the LSB, saturated to the i32 range).
    pub fn from_si(
        counter: u16,
        device_t_us: u32,
        status: u16,
        d_theta_rad: [f64; 3],
        d_v_mps: [f64; 3],
    ) -> Self {
        let q = |x: f64, lsb: f64| (x / lsb).round().clamp(i32::MIN as f64, i32::MAX as f64) as i32;
        Self {
            counter,
            device_t_us,
            status,
            d_theta_raw: d_theta_rad.map(|x| q(x, DTHETA_LSB_RAD)),
            d_v_raw: d_v_mps.map(|x| q(x, DV_LSB_MPS)),
        }
    }

    /// Angle increments, rad.
    pub fn d_theta_rad(&self) -> [f64; 3] {
        self.d_theta_raw.map(|x| f64::from(x) * DTHETA_LSB_RAD)
    }

    /// Velocity increments, m/s.
    pub fn d_v_mps(&self) -> [f64; 3] {
        self.d_v_raw.map(|x| f64::from(x) * DV_LSB_MPS)
    }

    /// Serialise to the 34-byte record (little-endian, CRC last).
    pub fn to_bytes(&self) -> [u8; RECORD_LEN] {
        let mut b = [0u8; RECORD_LEN];
        for (i, v) in self
            .d_theta_raw
            .iter()
            .chain(self.d_v_raw.iter())
            .enumerate()
        {
            b[4 * i..4 * i + 4].copy_from_slice(&v.to_le_bytes());
        }
        b[24..28].copy_from_slice(&self.device_t_us.to_le_bytes());
        b[28..30].copy_from_slice(&self.status.to_le_bytes());
        b[30..32].copy_from_slice(&self.counter.to_le_bytes());
        let crc = crc16_ccitt_false(&b[..32]);
        b[32..34].copy_from_slice(&crc.to_le_bytes());
        b
    }

    /// Parse a 34-byte record; `None` if the CRC does not match.
    pub fn from_bytes(b: &[u8; RECORD_LEN]) -> Option<Self> {
        let crc = u16::from_le_bytes([b[32], b[33]]);
        if crc16_ccitt_false(&b[..32]) != crc {
            return None;
        }
        let i32_at = |i: usize| i32::from_le_bytes([b[i], b[i + 1], b[i + 2], b[i + 3]]);
        Some(Self {
            d_theta_raw: [i32_at(0), i32_at(4), i32_at(8)],
            d_v_raw: [i32_at(12), i32_at(16), i32_at(20)],
            device_t_us: u32::from_le_bytes([b[24], b[25], b[26], b[27]]),
            status: u16::from_le_bytes([b[28], b[29]]),
            counter: u16::from_le_bytes([b[30], b[31]]),
        })
    }

    /// The five classic frames: data `[counter as u8, 7 record bytes]`,
    /// frame `k` on identifier `base_id + k` (the last is padded with 0).
    pub fn to_classic(&self) -> [[u8; 8]; CLASSIC_FRAMES] {
        let rec = self.to_bytes();
        let mut out = [[0u8; 8]; CLASSIC_FRAMES];
        for (k, f) in out.iter_mut().enumerate() {
            f[0] = self.counter as u8;
            for j in 0..CLASSIC_CHUNK {
                f[1 + j] = rec.get(k * CLASSIC_CHUNK + j).copied().unwrap_or(0);
            }
        }
        out
    }

    /// The CAN FD frame: the record then zero padding to [`FD_LEN`].
    pub fn to_fd(&self) -> [u8; FD_LEN] {
        let mut f = [0u8; FD_LEN];
        f[..RECORD_LEN].copy_from_slice(&self.to_bytes());
        f
    }

    /// Parse a CAN FD frame's data (at least [`RECORD_LEN`] bytes).
    pub fn from_fd(data: &[u8]) -> Option<Self> {
        let rec: &[u8; RECORD_LEN] = data.get(..RECORD_LEN)?.try_into().ok()?;
        Self::from_bytes(rec)
    }
}

/// J1939 decoding for automotive IMUs (SAE J1939-71 PGN 61482 "angular
/// rate", 1/128 deg/s per bit, offset -250 deg/s; PGN 61485 "acceleration",
/// 0.01 m/s^2 per bit, offset -320 m/s^2). 28 deg/h per bit: far too coarse
/// for calibration; published with the COARSE flag.
pub mod j1939 {
    /// PGN of angular rate.
    pub const PGN_ANGULAR_RATE: u32 = 61482;
    /// PGN of acceleration.
    pub const PGN_ACCELERATION: u32 = 61485;

    /// PGN of a 29-bit identifier (PDU2 format for these PGNs).
    pub fn pgn(id: u32) -> u32 {
        let pf = (id >> 16) & 0xFF;
        let ps = (id >> 8) & 0xFF;
        let dp = (id >> 24) & 0x3;
        if pf < 240 {
            (dp << 16) | (pf << 8)
        } else {
            (dp << 16) | (pf << 8) | ps
        }
    }

    fn u16_at(d: &[u8], i: usize) -> Option<u16> {
        Some(u16::from_le_bytes([*d.get(i)?, *d.get(i + 1)?]))
    }

    /// (pitch, roll, yaw) rate, rad/s, from PGN 61482 data; `None` for
    /// "not available" (0xFExx/0xFFxx) or short data.
    pub fn angular_rate(d: &[u8]) -> Option<[f64; 3]> {
        let f = |i| {
            let r = u16_at(d, i)?;
            (r < 0xFB00).then(|| (f64::from(r) / 128.0 - 250.0).to_radians())
        };
        Some([f(0)?, f(2)?, f(4)?])
    }

    /// (lateral, longitudinal, vertical) acceleration, m/s^2, from PGN 61485 data.
    pub fn acceleration(d: &[u8]) -> Option<[f64; 3]> {
        let f = |i| {
            let r = u16_at(d, i)?;
            (r < 0xFB00).then(|| f64::from(r) * 0.01 - 320.0)
        };
        Some([f(0)?, f(2)?, f(4)?])
    }
}
