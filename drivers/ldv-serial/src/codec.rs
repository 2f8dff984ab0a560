//! The LDV driver's codec for the shell (`driver_common::Shell`): serial
//! bytes in, `LdvSample`s out. Framing is [`Framer`]'s; this adds the
//! sample's flags, the unwrapped device clock, the reception time and the
//! counters of the driver's status.
use crate::proto::status;
use crate::Framer;
use driver_common::{Codec, Counts, DeviceClock, Rx};
use ldvnav_ipc::IpcError;
use ldvnav_types::{driver_kind, ldv_flags, LdvSample, SCHEMA_VERSION};

/// Serial bytes to `LdvSample`s.
#[derive(Debug, Clone, Default)]
pub struct LdvCodec {
    framer: Framer,
    device_clock: DeviceClock,
}

impl LdvCodec {
    /// A fresh framer.
    pub fn new() -> Self {
        Self::default()
    }

    /// The framer (its counters).
    pub fn framer(&self) -> &Framer {
        &self.framer
    }
}

impl Codec for LdvCodec {
    type Input = [u8];
    type Sample = LdvSample;
    const KIND: u32 = driver_kind::LDV_SERIAL;

    /// `rx`: reception time of the chunk, given to every frame it completes.
    fn push(
        &mut self,
        data: &[u8],
        rx: Rx,
        emit: &mut dyn FnMut(LdvSample) -> Result<(), IpcError>,
    ) -> Result<(), IpcError> {
        let mut t_ns = None; // one clock read per chunk, if any frame completes
        for &b in data {
            let Some(d) = self.framer.push(b) else {
                continue;
            };
            let mut flags = 0;
            if d.frame.status & status::VALID != 0 {
                flags |= ldv_flags::VALID;
            }
            if d.frame.status & status::LOW_SIGNAL != 0 {
                flags |= ldv_flags::LOW_SIGNAL;
            }
            if d.after_gap {
                flags |= ldv_flags::AFTER_GAP;
            }
            emit(LdvSample {
                schema: SCHEMA_VERSION,
                flags,
                seq: 0,
                t_ns: *t_ns.get_or_insert_with(|| rx.ns()),
                device_t_us: self.device_clock.unwrap(d.frame.device_t_us),
                device_counter: u32::from(d.frame.counter),
                device_status: u32::from(d.frame.status),
                speed_mps: d.frame.speed_mps(),
            })?;
        }
        Ok(())
    }

    fn counts(&self) -> Counts {
        let s = self.framer.stats;
        Counts {
            received: s.bytes,
            crc_errors: s.crc_errors,
            malformed: s.garbage_bytes,
            resyncs: s.resyncs,
            counter_gaps: s.counter_gaps,
            duplicates: s.duplicates,
            link_errors: 0,
        }
    }

    fn summary(&self) -> String {
        let s = self.framer.stats;
        format!(
            "{} bytes, {} CRC errors, {} resyncs, {} gaps",
            s.bytes, s.crc_errors, s.resyncs, s.counter_gaps
        )
    }
}
