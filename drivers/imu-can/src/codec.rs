//! The IMU driver's codec for the shell (`driver_common::Shell`): CAN frames
//! in, `ImuSample`s out. Reassembly and decoding are [`Reassembler`]'s; this
//! adds the sample's flags, the unwrapped device clock, the reception time
//! and the counters of the driver's status.
use crate::candump::RxFrame;
use crate::proto::status;
use crate::{CanIds, Reassembler};
use driver_common::{Codec, Counts, DeviceClock, Rx};
use ldvnav_ipc::IpcError;
use ldvnav_types::{driver_kind, imu_flags, ImuSample, SCHEMA_VERSION};

/// CAN frames to `ImuSample`s.
pub struct ImuCodec {
    reasm: Reassembler,
    dt_s: f64,
    device_clock: DeviceClock,
    error_frames: u64,
}

impl ImuCodec {
    /// For the protocol on `ids`, samples every `dt_s` seconds.
    pub fn new(ids: CanIds, dt_s: f64) -> Self {
        Self {
            reasm: Reassembler::new(ids),
            dt_s,
            device_clock: DeviceClock::default(),
            error_frames: 0,
        }
    }

    /// The reassembler (its counters).
    pub fn reassembler(&self) -> &Reassembler {
        &self.reasm
    }
}

impl Codec for ImuCodec {
    type Input = RxFrame;
    type Sample = ImuSample;
    const KIND: u32 = driver_kind::IMU_CAN;

    /// `rx`: reception time of the frame that completes a sample.
    fn push(
        &mut self,
        f: &RxFrame,
        rx: Rx,
        emit: &mut dyn FnMut(ImuSample) -> Result<(), IpcError>,
    ) -> Result<(), IpcError> {
        let Some(data) = f.payload(&mut self.error_frames) else {
            return Ok(());
        };
        let Some(d) = self.reasm.push(f.id, data) else {
            return Ok(());
        };
        let mut flags = imu_flags::VALID;
        if d.after_gap {
            flags |= imu_flags::AFTER_GAP;
        }
        if d.rec.status & status::SENSOR_FAULT != 0 {
            flags |= imu_flags::DEVICE_FAULT;
        }
        emit(ImuSample {
            schema: SCHEMA_VERSION,
            flags,
            seq: 0,
            t_ns: rx.ns(),
            device_t_us: self.device_clock.unwrap(d.rec.device_t_us),
            device_counter: u32::from(d.rec.counter),
            reserved: 0,
            dt_s: self.dt_s,
            d_theta_rad: d.rec.d_theta_rad(),
            d_v_mps: d.rec.d_v_mps(),
        })
    }

    fn counts(&self) -> Counts {
        let s = self.reasm.stats;
        Counts {
            received: s.frames,
            crc_errors: s.crc_errors,
            malformed: s.malformed + s.incomplete + s.foreign,
            resyncs: s.incomplete,
            counter_gaps: s.counter_gaps,
            duplicates: s.duplicates,
            link_errors: self.error_frames,
        }
    }

    fn summary(&self) -> String {
        let s = self.reasm.stats;
        format!(
            "{} frames, {} CRC errors, {} incomplete, {} gaps, {} error frames",
            s.frames, s.crc_errors, s.incomplete, s.counter_gaps, self.error_frames
        )
    }
}
