//! The TOML mapping of a vendor's DBC onto the IMU sample
//! (docs/protocols/dbc-imu.md): which message and signal is each gyro and
//! accelerometer axis of the IMU's right-forward-up frame (with its sign),
//! whether they are rates or increments and in which unit, the sample
//! counter and the device time, and which message completes a sample. It is
//! checked on its own ([`Checked`]) and then against the DBC
//! ([`super::DbcImuCodec::new`]); an error names the field.
use driver_common::{BadField, Checked};
use std::path::PathBuf;

/// What the gyro or accelerometer signals carry.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Quantity {
    /// Angular rate or acceleration, multiplied by the sample interval.
    #[default]
    Rate,
    /// Angle or velocity increment over the sample interval.
    Increment,
}

/// One axis: a signal of a message, and its sign into the IMU's axis.
#[derive(Debug, Clone, PartialEq, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AxisRef {
    /// DBC message name.
    pub message: String,
    /// DBC signal name.
    pub signal: String,
    /// +1 or -1: the sensor's axis along or against the IMU frame's.
    #[serde(default = "plus_one")]
    pub sign: f64,
}

fn plus_one() -> f64 {
    1.0
}

/// A signal without a sign (counter, time).
#[derive(Debug, Clone, PartialEq, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SignalRef {
    /// DBC message name.
    pub message: String,
    /// DBC signal name.
    pub signal: String,
    /// Unit of a time signal: `us`, `ms` or `s` (ignored for the counter).
    #[serde(default)]
    pub unit: String,
}

/// Three axes of one sensor.
#[derive(Debug, Clone, PartialEq, Default, serde::Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Triad {
    /// Rates or increments.
    #[serde(default)]
    pub quantity: Quantity,
    /// The physical unit the DBC's factor and offset give.
    pub unit: String,
    /// The IMU frame's right axis.
    pub right: AxisRef,
    /// Forward.
    pub forward: AxisRef,
    /// Up.
    pub up: AxisRef,
}

/// The mapping file.
#[derive(Debug, Clone, PartialEq, Default, serde::Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct DbcMapping {
    /// The DBC file (relative to the mapping file's directory).
    pub dbc: PathBuf,
    /// The IMU's nominal sample rate, Hz.
    pub sample_rate_hz: f64,
    /// The message whose arrival completes a sample (the last of each set).
    pub complete_on: String,
    /// The gyros.
    pub gyro: Triad,
    /// The accelerometers.
    pub accel: Triad,
    /// The device's sample counter (gaps and duplicates), if it sends one.
    pub counter: Option<SignalRef>,
    /// The device's time stamp, if it sends one.
    pub device_time: Option<SignalRef>,
}

/// The factor from `unit` to SI for a gyro (`gyro`) or accelerometer
/// quantity, or None if the unit is not one of its kind.
pub fn si_factor(gyro: bool, q: Quantity, unit: &str) -> Option<f64> {
    let deg = std::f64::consts::PI / 180.0;
    Some(match (gyro, q, unit) {
        (true, Quantity::Rate, "rad/s") => 1.0,
        (true, Quantity::Rate, "mrad/s") => 1e-3,
        (true, Quantity::Rate, "deg/s") => deg,
        (true, Quantity::Rate, "deg/h") => deg / 3600.0,
        (true, Quantity::Increment, "rad") => 1.0,
        (true, Quantity::Increment, "mrad") => 1e-3,
        (true, Quantity::Increment, "urad") => 1e-6,
        (true, Quantity::Increment, "deg") => deg,
        (false, Quantity::Rate, "m/s^2") => 1.0,
        (false, Quantity::Rate, "g") => 9.80665,
        (false, Quantity::Rate, "mg") => 9.80665e-3,
        (false, Quantity::Increment, "m/s") => 1.0,
        (false, Quantity::Increment, "mm/s") => 1e-3,
        _ => return None,
    })
}

/// The factor from a time signal's unit to µs.
pub fn time_factor_us(unit: &str) -> Option<f64> {
    match unit {
        "us" => Some(1.0),
        "ms" => Some(1e3),
        "s" => Some(1e6),
        _ => None,
    }
}

impl Checked for DbcMapping {
    fn check(&self) -> Result<(), BadField> {
        let bad = |field, reason: String| Err(BadField { field, reason });
        if self.dbc.as_os_str().is_empty() {
            return bad("dbc", "given (the vendor's DBC file)".into());
        }
        if !(self.sample_rate_hz.is_finite() && self.sample_rate_hz > 0.0) {
            return bad(
                "sample_rate_hz",
                format!("> 0 (not {})", self.sample_rate_hz),
            );
        }
        if self.complete_on.is_empty() {
            return bad(
                "complete_on",
                "given (the message that ends a sample)".into(),
            );
        }
        for (gyro, t, unit_field, axes) in [
            (
                true,
                &self.gyro,
                "gyro.unit",
                ["gyro.right", "gyro.forward", "gyro.up"],
            ),
            (
                false,
                &self.accel,
                "accel.unit",
                ["accel.right", "accel.forward", "accel.up"],
            ),
        ] {
            if si_factor(gyro, t.quantity, &t.unit).is_none() {
                return bad(unit_field, format!("a unit of its quantity, not '{}' ({:?}; rates: rad/s mrad/s deg/s deg/h, m/s^2 g mg; increments: rad mrad urad deg, m/s mm/s)", t.unit, t.quantity));
            }
            for (field, a) in axes.into_iter().zip([&t.right, &t.forward, &t.up]) {
                if a.message.is_empty() || a.signal.is_empty() {
                    return bad(field, "a message and a signal".into());
                }
                if a.sign != 1.0 && a.sign != -1.0 {
                    return bad(field, format!("of sign 1 or -1 (not {})", a.sign));
                }
            }
        }
        if let Some(t) = &self.device_time {
            if time_factor_us(&t.unit).is_none() {
                return bad(
                    "device_time.unit",
                    format!("us, ms or s (not '{}')", t.unit),
                );
            }
        }
        Ok(())
    }
}
