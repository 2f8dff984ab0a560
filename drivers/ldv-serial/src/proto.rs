//! The ldv-nav LDV serial protocol (docs/protocols/ldv-serial.md): 17-byte
//! binary frames `A5 5A 0C | counter u16 | speed i32 (1e-5 m/s) | device
//! time u32 (us) | status u8 | reserved u8 | CRC-16/CCITT-FALSE u16` (all
//! little-endian; the CRC covers the length byte and the payload).
//! Pure: no I/O, fixed storage, never panics on any byte sequence.
use driver_common::crc::crc16_ccitt_false;

/// First sync byte.
pub const SYNC0: u8 = 0xA5;
/// Second sync byte.
pub const SYNC1: u8 = 0x5A;
/// Payload length.
pub const PAYLOAD_LEN: u8 = 12;
/// Whole frame length.
pub const FRAME_LEN: usize = 17;
/// LSB of the speed, m/s.
pub const SPEED_LSB_MPS: f64 = 1e-5;

/// Status bits.
pub mod status {
    /// The reading is valid.
    pub const VALID: u8 = 1 << 0;
    /// Weak Doppler signal.
    pub const LOW_SIGNAL: u8 = 1 << 1;
}

/// One LDV frame's content.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct LdvFrame {
    /// Frame counter (wraps).
    pub counter: u16,
    /// Speed, LSB [`SPEED_LSB_MPS`].
    pub speed_raw: i32,
    /// Device time, us (wraps).
    pub device_t_us: u32,
    /// Status bits.
    pub status: u8,
}

impl LdvFrame {
    /// From SI (rounded, saturated).
    pub fn from_si(counter: u16, speed_mps: f64, device_t_us: u32, status: u8) -> Self {
        let raw = (speed_mps / SPEED_LSB_MPS)
            .round()
            .clamp(i32::MIN as f64, i32::MAX as f64) as i32;
        Self {
            counter,
            speed_raw: raw,
            device_t_us,
            status,
        }
    }

    /// Speed, m/s.
    pub fn speed_mps(&self) -> f64 {
        f64::from(self.speed_raw) * SPEED_LSB_MPS
    }

    /// Encode.
    pub fn to_bytes(&self) -> [u8; FRAME_LEN] {
        let mut b = [0u8; FRAME_LEN];
        b[0] = SYNC0;
        b[1] = SYNC1;
        b[2] = PAYLOAD_LEN;
        b[3..5].copy_from_slice(&self.counter.to_le_bytes());
        b[5..9].copy_from_slice(&self.speed_raw.to_le_bytes());
        b[9..13].copy_from_slice(&self.device_t_us.to_le_bytes());
        b[13] = self.status;
        b[14] = 0;
        let crc = crc16_ccitt_false(&b[2..15]);
        b[15..17].copy_from_slice(&crc.to_le_bytes());
        b
    }

    fn parse(b: &[u8; FRAME_LEN]) -> Option<Self> {
        if u16::from_le_bytes([b[15], b[16]]) != crc16_ccitt_false(&b[2..15]) {
            return None;
        }
        Some(Self {
            counter: u16::from_le_bytes([b[3], b[4]]),
            speed_raw: i32::from_le_bytes([b[5], b[6], b[7], b[8]]),
            device_t_us: u32::from_le_bytes([b[9], b[10], b[11], b[12]]),
            status: b[13],
        })
    }
}

/// Counters of the framer.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct FramerStats {
    /// Bytes offered.
    pub bytes: u64,
    /// Frames decoded.
    pub frames: u64,
    /// Frames with a bad CRC.
    pub crc_errors: u64,
    /// Times the framer dropped bytes to find the next sync.
    pub resyncs: u64,
    /// Bytes skipped outside frames.
    pub garbage_bytes: u64,
    /// Frames lost according to the counter.
    pub counter_gaps: u64,
    /// Repeated frames dropped.
    pub duplicates: u64,
}

/// A decoded frame and whether frames were lost just before it.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Decoded {
    /// The frame.
    pub frame: LdvFrame,
    /// The counter jumped before it.
    pub after_gap: bool,
}

/// Byte-wise framer with resynchronisation.
#[derive(Debug, Clone)]
pub struct Framer {
    buf: [u8; FRAME_LEN],
    n: usize,
    last_counter: Option<u16>,
    /// Counters.
    pub stats: FramerStats,
}

impl Default for Framer {
    fn default() -> Self {
        Self::new()
    }
}

impl Framer {
    /// New framer.
    pub fn new() -> Self {
        Self {
            buf: [0; FRAME_LEN],
            n: 0,
            last_counter: None,
            stats: FramerStats::default(),
        }
    }

    /// Offer one byte; returns a frame when one completes.
    pub fn push(&mut self, b: u8) -> Option<Decoded> {
        self.stats.bytes += 1;
        self.buf[self.n] = b;
        self.n += 1;
        if !self.prefix_ok() {
            self.resync();
            return None;
        }
        if self.n < FRAME_LEN {
            return None;
        }
        self.n = 0;
        match LdvFrame::parse(&self.buf) {
            Some(f) => self.accept(f),
            None => {
                self.stats.crc_errors += 1;
                // Look for a frame start inside the rejected bytes.
                self.n = FRAME_LEN;
                self.drop_front(1);
                None
            }
        }
    }

    /// The buffered bytes can still begin a frame.
    fn prefix_ok(&self) -> bool {
        let b = &self.buf[..self.n];
        (b.is_empty() || b[0] == SYNC0)
            && (b.len() < 2 || b[1] == SYNC1)
            && (b.len() < 3 || b[2] == PAYLOAD_LEN)
    }

    fn resync(&mut self) {
        self.drop_front(1);
    }

    /// Drop at least `k` bytes from the front, then up to the next possible frame start.
    fn drop_front(&mut self, k: usize) {
        let mut start = k.min(self.n);
        loop {
            let rest = &self.buf[start..self.n];
            let ok = (rest.is_empty() || rest[0] == SYNC0)
                && (rest.len() < 2 || rest[1] == SYNC1)
                && (rest.len() < 3 || rest[2] == PAYLOAD_LEN);
            if ok {
                break;
            }
            start += 1;
        }
        if start > 0 {
            self.stats.resyncs += 1;
            self.stats.garbage_bytes += start as u64;
            self.buf.copy_within(start..self.n, 0);
            self.n -= start;
        }
    }

    fn accept(&mut self, f: LdvFrame) -> Option<Decoded> {
        let mut after_gap = false;
        if let Some(last) = self.last_counter {
            let step = f.counter.wrapping_sub(last);
            if step == 0 {
                self.stats.duplicates += 1;
                return None;
            }
            if step > 1 {
                self.stats.counter_gaps += if step < 0x8000 {
                    u64::from(step - 1)
                } else {
                    1
                };
                after_gap = true;
            }
        }
        self.last_counter = Some(f.counter);
        self.stats.frames += 1;
        Some(Decoded {
            frame: f,
            after_gap,
        })
    }
}

/// The ASCII bench format: `$LDV,<counter>,<speed m/s>,<status hex>*HH\r\n`
/// with `HH` the XOR of the bytes between `$` and `*` (NMEA style).
pub mod ascii {
    use super::LdvFrame;

    /// Format a frame as one line.
    pub fn format(f: &LdvFrame) -> String {
        let body = format!("LDV,{},{:.5},{:02X}", f.counter, f.speed_mps(), f.status);
        let cs = body.bytes().fold(0u8, |a, b| a ^ b);
        format!("${body}*{cs:02X}\r\n")
    }

    /// Parse one line (without or with the line ending); `None` if malformed.
    pub fn parse(line: &str) -> Option<LdvFrame> {
        let line = line.trim_end_matches(['\r', '\n']);
        let body = line.strip_prefix('$')?;
        let (body, cs) = body.split_once('*')?;
        let want = u8::from_str_radix(cs, 16).ok()?;
        if body.bytes().fold(0u8, |a, b| a ^ b) != want {
            return None;
        }
        let mut it = body.split(',');
        if it.next()? != "LDV" {
            return None;
        }
        let counter: u16 = it.next()?.parse().ok()?;
        let speed: f64 = it.next()?.parse().ok()?;
        let status = u8::from_str_radix(it.next()?, 16).ok()?;
        if it.next().is_some() || !speed.is_finite() {
            return None;
        }
        Some(LdvFrame::from_si(counter, speed, 0, status))
    }
}
