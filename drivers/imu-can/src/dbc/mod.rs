//! Any CAN IMU from its vendor's DBC (docs/protocols/dbc-imu.md): the DBC
//! parsed with `can-dbc`, the [`mapping`] checked against it at start-up
//! (every message and signal named exists, fits its frame and has a unit of
//! its kind; an error names the mapping's field), then frames decoded by
//! [`signal`] and assembled into `ImuSample`s: each axis's latest value,
//! a sample emitted when the `complete_on` message arrives with every axis
//! fresh since the last one. Multiplexed messages (an axis only in frames
//! whose multiplexor has its value), extended identifiers, Intel and
//! Motorola order, signed signals, factor and offset.
pub mod counter;
mod encode;
mod lookup;
pub mod mapping;
pub mod signal;

pub use encode::Frame;
pub use lookup::{find_msg, find_signal, multiplexor_of, parse_dbc, read_dbc_text};

use crate::candump::RxFrame;
use driver_common::{BadField, Codec, Counts, DeviceClock, Rx};
use ldvnav_ipc::IpcError;
use ldvnav_types::{driver_kind, imu_flags, ImuSample, SCHEMA_VERSION};
use mapping::{si_factor, time_factor_us, AxisRef, DbcMapping, Quantity, SignalRef};
use signal::{mux_value, SignalCodec};

/// A mapped signal: where it is, how to decode it, its latest value.
#[derive(Debug, Clone, Copy)]
struct Bound {
    msg: usize,
    codec: SignalCodec,
    mux: Option<u64>,
    scale: f64,
    value: Option<f64>,
}

/// A mapped message.
#[derive(Debug, Clone)]
struct Msg {
    id: u32,
    name: String,
    needed: usize,
    multiplexor: Option<SignalCodec>,
}

/// DBC-mapped CAN frames to `ImuSample`s.
pub struct DbcImuCodec {
    msgs: Vec<Msg>,
    /// Gyro right, forward, up; accelerometer right, forward, up.
    axes: [Bound; 6],
    counter: Option<(Bound, u32)>,
    time: Option<Bound>,
    complete_on: usize,
    dt_s: f64,
    rate: [bool; 2],
    clock: DeviceClock,
    last_counter: counter::RollingCounter,
    c: Counts,
    foreign: u64,
    error_frames: u64,
}

impl DbcImuCodec {
    /// The codec of `map` over the DBC text `dbc_text`, or the field of the
    /// mapping that does not fit the DBC.
    pub fn new(map: &DbcMapping, dbc_text: &str) -> Result<Self, BadField> {
        driver_common::Checked::check(map)?;
        let dbc = parse_dbc(dbc_text)?;
        let mut msgs: Vec<Msg> = Vec::new();
        let mut bind = |field: &'static str, msg: &str, sig: &str, scale: f64| {
            let (m, s, codec) = find_signal(&dbc, msg, sig, field)?;
            let i = match msgs.iter().position(|x| x.name == m.name) {
                Some(i) => i,
                None => {
                    let multiplexor = multiplexor_of(m).transpose().map_err(|r| BadField {
                        field,
                        reason: format!("multiplexor of {msg}: {r}"),
                    })?;
                    msgs.push(Msg {
                        id: m.id.raw() & 0x1FFF_FFFF,
                        name: m.name.clone(),
                        needed: m.size as usize,
                        multiplexor,
                    });
                    msgs.len() - 1
                }
            };
            let mux = mux_value(s);
            if mux.is_some() && msgs[i].multiplexor.is_none() {
                return Err(BadField {
                    field,
                    reason: format!("signal {sig} is multiplexed but {msg} has no multiplexor"),
                });
            }
            Ok(Bound {
                msg: i,
                codec,
                mux,
                scale,
                value: None,
            })
        };
        let axis = |gyro: bool, q: Quantity, unit: &str, a: &AxisRef| {
            si_factor(gyro, q, unit).unwrap_or(f64::NAN) * a.sign
        };
        let (g, a) = (&map.gyro, &map.accel);
        let axes = [
            bind(
                "gyro.right",
                &g.right.message,
                &g.right.signal,
                axis(true, g.quantity, &g.unit, &g.right),
            )?,
            bind(
                "gyro.forward",
                &g.forward.message,
                &g.forward.signal,
                axis(true, g.quantity, &g.unit, &g.forward),
            )?,
            bind(
                "gyro.up",
                &g.up.message,
                &g.up.signal,
                axis(true, g.quantity, &g.unit, &g.up),
            )?,
            bind(
                "accel.right",
                &a.right.message,
                &a.right.signal,
                axis(false, a.quantity, &a.unit, &a.right),
            )?,
            bind(
                "accel.forward",
                &a.forward.message,
                &a.forward.signal,
                axis(false, a.quantity, &a.unit, &a.forward),
            )?,
            bind(
                "accel.up",
                &a.up.message,
                &a.up.signal,
                axis(false, a.quantity, &a.unit, &a.up),
            )?,
        ];
        let counter = match &map.counter {
            Some(SignalRef {
                message, signal, ..
            }) => {
                let b = bind("counter", message, signal, 1.0)?;
                Some((b, u32::from(b.codec.size)))
            }
            None => None,
        };
        let time = match &map.device_time {
            Some(t) => Some(bind(
                "device_time",
                &t.message,
                &t.signal,
                time_factor_us(&t.unit).unwrap_or(f64::NAN),
            )?),
            None => None,
        };
        let complete_on = find_msg(&dbc, &map.complete_on, "complete_on")?;
        let complete_on = msgs
            .iter()
            .position(|m| m.name == complete_on.name)
            .ok_or_else(|| BadField {
                field: "complete_on",
                reason: format!(
                    "message {} carries none of the mapped signals",
                    map.complete_on
                ),
            })?;
        if msgs[complete_on].multiplexor.is_some() {
            return Err(BadField {
                field: "complete_on",
                reason: format!(
                    "message {} has a multiplexor: a sample must end on one frame, name a message without one",
                    map.complete_on
                ),
            });
        }
        Ok(Self {
            msgs,
            axes,
            counter,
            time,
            complete_on,
            dt_s: 1.0 / map.sample_rate_hz,
            rate: [g.quantity == Quantity::Rate, a.quantity == Quantity::Rate],
            clock: DeviceClock::default(),
            last_counter: Default::default(),
            c: Counts::default(),
            foreign: 0,
            error_frames: 0,
        })
    }

    /// The codec of the mapping file at `path` and the DBC it names
    /// (relative to the mapping's directory); errors name the file and field.
    pub fn open(path: &std::path::Path) -> Result<Self, driver_common::DriverError> {
        let map: DbcMapping = driver_common::load_config(Some(path))?;
        let dbc_path = path
            .parent()
            .unwrap_or(std::path::Path::new("."))
            .join(&map.dbc);
        let bad = |reason: String| driver_common::DriverError::Config {
            path: path.display().to_string(),
            reason,
        };
        let text = read_dbc_text(&dbc_path)
            .map_err(|e| bad(format!("dbc: cannot read {}: {e}", dbc_path.display())))?;
        Self::new(&map, &text).map_err(|f| bad(format!("{}: {}", f.field, f.reason)))
    }

    /// Frames of messages the mapping does not use (a car's other traffic).
    pub fn foreign(&self) -> u64 {
        self.foreign
    }

    fn take(b: &mut Bound, data: &[u8], mux: Option<u64>) {
        if b.mux.is_none() || b.mux == mux {
            if let Some(v) = b.codec.value(data) {
                b.value = Some(v * b.scale);
            }
        }
    }
}

impl Codec for DbcImuCodec {
    type Input = RxFrame;
    type Sample = ImuSample;
    const KIND: u32 = driver_kind::IMU_CAN;

    fn push(
        &mut self,
        f: &RxFrame,
        rx: Rx,
        emit: &mut dyn FnMut(ImuSample) -> Result<(), IpcError>,
    ) -> Result<(), IpcError> {
        self.c.received += 1;
        let Some(data) = f.payload(&mut self.error_frames) else {
            return Ok(());
        };
        let Some(mi) = self.msgs.iter().position(|m| m.id == f.id) else {
            self.foreign += 1;
            return Ok(());
        };
        if data.len() < self.msgs[mi].needed {
            self.c.malformed += 1;
            return Ok(());
        }
        let mux = self.msgs[mi]
            .multiplexor
            .and_then(|m| m.raw(data))
            .map(|r| r as u64);
        for b in self.axes.iter_mut().filter(|b| b.msg == mi) {
            Self::take(b, data, mux);
        }
        for b in self
            .counter
            .iter_mut()
            .map(|c| &mut c.0)
            .chain(self.time.iter_mut())
        {
            if b.msg == mi {
                Self::take(b, data, mux);
            }
        }
        if mi != self.complete_on {
            return Ok(());
        }
        // A sample needs every axis since the last one (and its counter and time).
        let fresh = self.axes.iter().all(|b| b.value.is_some())
            && self.counter.is_none_or(|c| c.0.value.is_some())
            && self.time.is_none_or(|b| b.value.is_some());
        let vals: [f64; 6] = std::array::from_fn(|i| self.axes[i].value.unwrap_or(f64::NAN));
        let counter = self
            .counter
            .as_mut()
            .and_then(|c| c.0.value.take().map(|v| (v, c.1)));
        let time_us = self.time.as_mut().and_then(|b| b.value.take());
        for b in &mut self.axes {
            b.value = None;
        }
        if !fresh || vals.iter().any(|v| !v.is_finite()) {
            self.c.resyncs += 1;
            return Ok(());
        }
        let mut flags = imu_flags::VALID;
        let mut device_counter = 0;
        if let Some((v, bits)) = counter {
            let n = v as u64;
            match self.last_counter.step(n, bits as u16) {
                counter::CounterStep::Duplicate => {
                    self.c.duplicates += 1;
                    return Ok(());
                }
                counter::CounterStep::Gap(k) => {
                    self.c.counter_gaps += k;
                    flags |= imu_flags::AFTER_GAP;
                }
                counter::CounterStep::Next => {}
            }
            device_counter = n as u32;
        }
        let (kg, ka) = (
            if self.rate[0] { self.dt_s } else { 1.0 },
            if self.rate[1] { self.dt_s } else { 1.0 },
        );
        emit(ImuSample {
            schema: SCHEMA_VERSION,
            flags,
            seq: 0,
            t_ns: rx.ns(),
            // A 32-bit µs clock, unwrapped as the native protocol's; without
            // one the frame's own time (its reception, or the log's), the
            // clock every device on the bus shares (docs/protocols/dbc-imu.md).
            device_t_us: time_us
                .map(|t| self.clock.unwrap((t as u64 & 0xFFFF_FFFF) as u32))
                .unwrap_or(f.t_us),
            device_counter,
            reserved: 0,
            dt_s: self.dt_s,
            d_theta_rad: [vals[0] * kg, vals[1] * kg, vals[2] * kg],
            d_v_mps: [vals[3] * ka, vals[4] * ka, vals[5] * ka],
        })
    }

    fn counts(&self) -> Counts {
        Counts {
            link_errors: self.error_frames,
            ..self.c
        }
    }

    fn summary(&self) -> String {
        format!(
            "{} frames ({} of other messages), {} short, {} incomplete samples, {} gaps, {} error frames",
            self.c.received, self.foreign, self.c.malformed, self.c.resyncs, self.c.counter_gaps, self.error_frames
        )
    }
}
