//! Reassembly of IMU samples from CAN frames, with every kind of loss and
//! corruption counted (docs/protocols/imu-can.md, "Receiver rules").
//! Fixed storage, no allocation, no panic on any input.
use crate::proto::{ImuRecord, CLASSIC_CHUNK, CLASSIC_FRAMES, RECORD_LEN};

/// Counters of everything the decoder saw and dropped.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct DecodeStats {
    /// Frames offered.
    pub frames: u64,
    /// Frames with an identifier outside the protocol (ignored).
    pub foreign: u64,
    /// Frames of the wrong length or conflicting duplicates.
    pub malformed: u64,
    /// Samples whose CRC failed.
    pub crc_errors: u64,
    /// Samples abandoned with frames missing.
    pub incomplete: u64,
    /// Duplicated frames or samples dropped.
    pub duplicates: u64,
    /// Samples lost according to the device counter.
    pub counter_gaps: u64,
    /// Samples decoded.
    pub decoded: u64,
}

/// A decoded sample and whether samples were lost just before it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Decoded {
    /// The sample.
    pub rec: ImuRecord,
    /// The device counter jumped before this sample.
    pub after_gap: bool,
}

/// Identifiers of the protocol.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CanIds {
    /// First of the five classic-frame identifiers.
    pub classic_base: u32,
    /// The CAN FD identifier.
    pub fd: u32,
}

impl Default for CanIds {
    fn default() -> Self {
        Self {
            classic_base: 0x100,
            fd: 0x110,
        }
    }
}

/// The reassembler.
#[derive(Debug, Clone)]
pub struct Reassembler {
    ids: CanIds,
    parts: [[u8; CLASSIC_CHUNK]; CLASSIC_FRAMES],
    have: u8,
    counter_byte: u8,
    active: bool,
    last_counter: Option<u16>,
    /// Counters.
    pub stats: DecodeStats,
}

const ALL: u8 = (1 << CLASSIC_FRAMES) - 1;

impl Reassembler {
    /// New reassembler for `ids`.
    pub fn new(ids: CanIds) -> Self {
        Self {
            ids,
            parts: [[0; CLASSIC_CHUNK]; CLASSIC_FRAMES],
            have: 0,
            counter_byte: 0,
            active: false,
            last_counter: None,
            stats: DecodeStats::default(),
        }
    }

    /// Offer one frame (classic or FD, by identifier). Returns a sample when one completes.
    pub fn push(&mut self, id: u32, data: &[u8]) -> Option<Decoded> {
        self.stats.frames += 1;
        if id == self.ids.fd {
            return self.push_fd(data);
        }
        let k = id.wrapping_sub(self.ids.classic_base) as usize;
        if k >= CLASSIC_FRAMES {
            self.stats.foreign += 1;
            return None;
        }
        if data.len() != 8 {
            self.stats.malformed += 1;
            return None;
        }
        let cb = data[0];
        let chunk: [u8; CLASSIC_CHUNK] = [
            data[1], data[2], data[3], data[4], data[5], data[6], data[7],
        ];
        if self.active && cb != self.counter_byte {
            // A new sample started before the previous one completed.
            self.stats.incomplete += 1;
            self.active = false;
        }
        if !self.active {
            self.active = true;
            self.counter_byte = cb;
            self.have = 0;
        }
        let bit = 1u8 << k;
        if self.have & bit != 0 {
            if self.parts[k] == chunk {
                self.stats.duplicates += 1;
            } else {
                // Two different frames claim the same slot: trust neither.
                self.stats.malformed += 1;
                self.active = false;
            }
            return None;
        }
        self.parts[k] = chunk;
        self.have |= bit;
        if self.have != ALL {
            return None;
        }
        self.active = false;
        let mut rec = [0u8; RECORD_LEN];
        for (i, b) in rec.iter_mut().enumerate() {
            *b = self.parts[i / CLASSIC_CHUNK][i % CLASSIC_CHUNK];
        }
        let Some(r) = ImuRecord::from_bytes(&rec) else {
            self.stats.crc_errors += 1;
            return None;
        };
        if r.counter as u8 != cb {
            self.stats.malformed += 1;
            return None;
        }
        self.accept(r)
    }

    fn push_fd(&mut self, data: &[u8]) -> Option<Decoded> {
        if data.len() < RECORD_LEN {
            self.stats.malformed += 1;
            return None;
        }
        match ImuRecord::from_fd(data) {
            Some(r) => self.accept(r),
            None => {
                self.stats.crc_errors += 1;
                None
            }
        }
    }

    /// Sample-level rules: duplicates dropped, counter gaps counted.
    fn accept(&mut self, r: ImuRecord) -> Option<Decoded> {
        let mut after_gap = false;
        if let Some(last) = self.last_counter {
            let step = r.counter.wrapping_sub(last);
            if step == 0 {
                self.stats.duplicates += 1;
                return None;
            }
            if step > 1 {
                // A jump backwards shows as a huge forward step: a device reset;
                // count it as one gap rather than tens of thousands of samples.
                let lost = if step < 0x8000 {
                    u64::from(step - 1)
                } else {
                    1
                };
                self.stats.counter_gaps += lost;
                after_gap = true;
            }
        }
        self.last_counter = Some(r.counter);
        self.stats.decoded += 1;
        Some(Decoded { rec: r, after_gap })
    }
}
