//! # can-speed: the car's own speed from its CAN
//!
//! Every car sends its wheel speeds on its CAN, and open DBC collections
//! describe them; a team without an LDV calibrates the odometer's lever arm
//! the same way (docs/protocols/can-speed.md). The mapping names the speed
//! signals (the two rear wheels, whose mean is the speed of the rear axle's
//! centre, or one vehicle-speed signal) and their unit; each frame of the
//! `complete_on` message with every signal fresh is one reading, published
//! as an `LdvSample` flagged `WHEEL_ODOMETER`, stamped with the frame's own
//! time (the bus clock an IMU on the same bus shares). Decoding is
//! `imu_can::dbc`'s.
#![forbid(unsafe_code)]
use driver_common::{BadField, Checked, Codec, Counts, DriverError, Rx};
use imu_can::candump::RxFrame;
use imu_can::dbc::counter::{CounterStep, RollingCounter};
use imu_can::dbc::mapping::SignalRef;
use imu_can::dbc::signal::{mux_value, SignalCodec};
use imu_can::dbc::{find_msg, find_signal, multiplexor_of, parse_dbc, read_dbc_text, Frame};
use ldvnav_ipc::IpcError;
use ldvnav_types::{driver_kind, ldv_flags, LdvSample, SCHEMA_VERSION};
use std::path::{Path, PathBuf};

/// The mapping file.
#[derive(Debug, Clone, PartialEq, Default, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SpeedMapping {
    /// The car's DBC (relative to the mapping file's directory).
    pub dbc: PathBuf,
    /// The message whose frame makes one reading.
    pub complete_on: String,
    /// Unit of the signals: `km/h`, `m/s` or `mph`.
    pub unit: String,
    /// The speed is the mean of these (e.g. the rear wheels), or this one.
    pub signals: Vec<SignalRef>,
    /// A rolling counter of the message, if it has one.
    pub counter: Option<SignalRef>,
}

/// The factor from `unit` to m/s.
pub fn unit_factor(unit: &str) -> Option<f64> {
    match unit {
        "km/h" => Some(1.0 / 3.6),
        "m/s" => Some(1.0),
        "mph" => Some(0.44704),
        _ => None,
    }
}

impl Checked for SpeedMapping {
    fn check(&self) -> Result<(), BadField> {
        let bad = |field, reason: &str| {
            Err(BadField {
                field,
                reason: reason.into(),
            })
        };
        if self.dbc.as_os_str().is_empty() {
            return bad("dbc", "given (the car's DBC file)");
        }
        if self.complete_on.is_empty() {
            return bad("complete_on", "given (the message of one reading)");
        }
        if unit_factor(&self.unit).is_none() {
            return bad("unit", "km/h, m/s or mph");
        }
        if self.signals.is_empty() || self.signals.len() > 8 {
            return bad("signals", "1 to 8 speed signals (their mean is the speed)");
        }
        Ok(())
    }
}

/// One mapped signal.
#[derive(Debug, Clone, Copy)]
struct Bound {
    id: u32,
    codec: SignalCodec,
    mux: Option<u64>,
    mux_codec: Option<SignalCodec>,
    value: Option<f64>,
}

/// Frames of the car's speed messages to `LdvSample`s.
pub struct SpeedCodec {
    signals: Vec<Bound>,
    counter: Option<Bound>,
    complete_id: u32,
    factor: f64,
    last_counter: RollingCounter,
    c: Counts,
    foreign: u64,
}

impl SpeedCodec {
    /// The codec of `map` over the DBC text, or the mapping's field that does not fit.
    pub fn new(map: &SpeedMapping, dbc_text: &str) -> Result<Self, BadField> {
        map.check()?;
        let dbc = parse_dbc(dbc_text)?;
        let bind = |field, r: &SignalRef| -> Result<Bound, BadField> {
            let (m, s, codec) = find_signal(&dbc, &r.message, &r.signal, field)?;
            let mux_codec = match mux_value(s) {
                Some(_) => {
                    Some(
                        multiplexor_of(m)
                            .and_then(Result::ok)
                            .ok_or_else(|| BadField {
                                field,
                                reason: format!(
                                    "{} is multiplexed without a decodable multiplexor",
                                    r.signal
                                ),
                            })?,
                    )
                }
                None => None,
            };
            Ok(Bound {
                id: m.id.raw() & 0x1FFF_FFFF,
                codec,
                mux: mux_value(s),
                mux_codec,
                value: None,
            })
        };
        let signals = map
            .signals
            .iter()
            .map(|r| bind("signals", r))
            .collect::<Result<Vec<_>, _>>()?;
        let counter = map
            .counter
            .as_ref()
            .map(|r| bind("counter", r))
            .transpose()?;
        let complete_id = find_msg(&dbc, &map.complete_on, "complete_on")?.id.raw() & 0x1FFF_FFFF;
        if !signals.iter().any(|b| b.id == complete_id) {
            return Err(BadField {
                field: "complete_on",
                reason: format!(
                    "message {} carries none of the speed signals",
                    map.complete_on
                ),
            });
        }
        Ok(Self {
            signals,
            counter,
            complete_id,
            factor: unit_factor(&map.unit).unwrap_or(f64::NAN),
            last_counter: RollingCounter::default(),
            c: Counts::default(),
            foreign: 0,
        })
    }

    /// The codec of the mapping file at `path` and the DBC it names.
    pub fn open(path: &Path) -> Result<Self, DriverError> {
        let map: SpeedMapping = driver_common::load_config(Some(path))?;
        let dbc_path = path.parent().unwrap_or(Path::new(".")).join(&map.dbc);
        let bad = |reason: String| DriverError::Config {
            path: path.display().to_string(),
            reason,
        };
        let text = read_dbc_text(&dbc_path)
            .map_err(|e| bad(format!("dbc: cannot read {}: {e}", dbc_path.display())))?;
        Self::new(&map, &text).map_err(|f| bad(format!("{}: {}", f.field, f.reason)))
    }

    /// Frames of messages the mapping does not use.
    pub fn foreign(&self) -> u64 {
        self.foreign
    }

    /// The frames of one reading: the signals `speeds_mps` (one per mapped
    /// signal, in order) and the counter, for replaying a simulated drive.
    /// Assumes the signals share the `complete_on` message (one frame).
    pub fn encode(&self, speeds_mps: &[f64], counter: u64, dlc: usize) -> Frame {
        let mut data = vec![0u8; dlc];
        for (b, v) in self.signals.iter().zip(speeds_mps) {
            b.codec.encode(v / self.factor, &mut data);
        }
        if let Some(b) = &self.counter {
            let modulo = 2f64.powi(i32::from(b.codec.size));
            b.codec.encode((counter as f64) % modulo, &mut data);
        }
        (self.complete_id, data)
    }
}

fn take(b: &mut Bound, id: u32, data: &[u8]) {
    if b.id != id {
        return;
    }
    let mux = b.mux_codec.and_then(|m| m.raw(data)).map(|r| r as u64);
    if b.mux.is_none() || b.mux == mux {
        b.value = b.codec.value(data).or(b.value);
    }
}

impl Codec for SpeedCodec {
    type Input = RxFrame;
    type Sample = LdvSample;
    const KIND: u32 = driver_kind::CAN_SPEED;

    fn push(
        &mut self,
        f: &RxFrame,
        rx: Rx,
        emit: &mut dyn FnMut(LdvSample) -> Result<(), IpcError>,
    ) -> Result<(), IpcError> {
        self.c.received += 1;
        let Some(data) = f.payload(&mut self.c.link_errors) else {
            return Ok(());
        };
        let mine = self
            .signals
            .iter()
            .chain(&self.counter)
            .any(|b| b.id == f.id);
        if !mine {
            self.foreign += 1;
            return Ok(());
        }
        if self
            .signals
            .iter()
            .chain(&self.counter)
            .any(|b| b.id == f.id && data.len() < b.codec.bytes_needed())
        {
            self.c.malformed += 1;
            return Ok(());
        }
        for b in self.signals.iter_mut().chain(self.counter.iter_mut()) {
            take(b, f.id, data);
        }
        if f.id != self.complete_id {
            return Ok(());
        }
        let vals: Vec<Option<f64>> = self.signals.iter_mut().map(|b| b.value.take()).collect();
        let counter = self
            .counter
            .as_mut()
            .and_then(|b| b.value.take().map(|v| (v as u64, b.codec.size)));
        if vals.iter().any(|v| v.is_none_or(|x| !x.is_finite())) {
            self.c.resyncs += 1;
            return Ok(());
        }
        let mean = vals.iter().flatten().sum::<f64>() / vals.len() as f64;
        let mut flags = ldv_flags::VALID | ldv_flags::WHEEL_ODOMETER;
        let mut device_counter = 0;
        if let Some((n, bits)) = counter {
            match self.last_counter.step(n, bits) {
                CounterStep::Duplicate => {
                    self.c.duplicates += 1;
                    return Ok(());
                }
                CounterStep::Gap(k) => {
                    self.c.counter_gaps += k;
                    flags |= ldv_flags::AFTER_GAP;
                }
                CounterStep::Next => {}
            }
            device_counter = n as u32;
        }
        emit(LdvSample {
            schema: SCHEMA_VERSION,
            flags,
            seq: 0,
            t_ns: rx.ns(),
            device_t_us: f.t_us,
            device_counter,
            device_status: 0,
            speed_mps: mean * self.factor,
        })
    }

    fn counts(&self) -> Counts {
        self.c
    }

    fn summary(&self) -> String {
        format!(
            "{} frames ({} of other messages), {} short, {} incomplete readings, {} gaps",
            self.c.received, self.foreign, self.c.malformed, self.c.resyncs, self.c.counter_gaps
        )
    }
}
