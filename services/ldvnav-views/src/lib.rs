//! # ldvnav-views: what a viewer sees of ldv-nav
//!
//! The system's messages turned into the channels a Foxglove user opens
//! (docs/services.md, "Foxglove"): the positions and the pose in Foxglove's
//! well-known schemas ([`geo`]) and JSON plot channels of the calibration,
//! the compensated velocity and the health ([`plots`]), each decimated to
//! what a viewer needs. One code path for the MCAP export
//! (`ldvnav-log-export --mcap`) and the live WebSocket bridge
//! (`ldvnav-foxglove`), so a recorded drive and a live one look the same.
//! Pure: records in, JSON out; no I/O, no clock.
#![forbid(unsafe_code)]
pub mod geo;
pub mod plots;

use ldvnav_log::Record;
use serde_json::{json, Value};

/// One channel of the views: its topic and schema name.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ViewChannel {
    /// Topic (MCAP and WebSocket).
    pub topic: &'static str,
    /// Schema name (Foxglove's own for the well-known ones).
    pub schema: &'static str,
}

/// Number of channels of [`Views`].
pub const N_CHANNELS: usize = geo::CHANNELS.len() + plots::CHANNELS.len();

/// Every channel, in the index order of [`Views::push`]: [`geo::CHANNELS`]
/// then [`plots::CHANNELS`].
pub fn channels() -> [ViewChannel; N_CHANNELS] {
    std::array::from_fn(|i| {
        if i < geo::CHANNELS.len() {
            geo::CHANNELS[i]
        } else {
            plots::CHANNELS[i - geo::CHANNELS.len()]
        }
    })
}

/// The JSON schema of channel `index` of [`channels`].
pub fn channel_schema(index: usize) -> Value {
    let ch = channels()[index];
    if index < geo::CHANNELS.len() {
        geo::json_schema(ch.schema)
    } else {
        plots::json_schema(index - geo::CHANNELS.len())
    }
}

/// The geographic and the plot views together, each channel at most
/// `rate_hz` (the statuses and the calibration come at most at their own
/// 1 Hz and on change, so they pass undecimated below it).
#[derive(Debug, Clone)]
pub struct Views {
    geo: geo::GeoViews,
    plots: plots::PlotViews,
}

impl Views {
    /// Channels at most `rate_hz` (> 0) each.
    pub fn new(rate_hz: f64) -> Self {
        Self {
            geo: geo::GeoViews::new(rate_hz),
            plots: plots::PlotViews::new(rate_hz),
        }
    }

    /// The local ENU frame's origin of the pose, once seen.
    pub fn origin(&self) -> Option<nav_core::Geodetic> {
        self.geo.origin()
    }

    /// The view messages of `r` (index into [`channels`], JSON) stamped
    /// `wall_ns` (ns since the Unix epoch).
    pub fn push(&mut self, r: &Record, wall_ns: u64) -> Vec<(usize, Value)> {
        let mut out = self.geo.push(r, wall_ns);
        if let Some(v) = self.plots.push(r, wall_ns) {
            out.push((geo::CHANNELS.len() + v.0, v.1));
        }
        out
    }
}

/// A Foxglove time stamp of `wall_ns`.
pub fn stamp(wall_ns: u64) -> Value {
    json!({"sec": wall_ns / 1_000_000_000, "nsec": wall_ns % 1_000_000_000})
}

/// A JSON schema titled `title` that types every field of the sample
/// object `v` (numbers, integers, booleans, strings, arrays, nested
/// objects), as Foxglove's Plot and Raw Messages panels read it.
pub fn schema_of(title: &str, v: &Value) -> Value {
    let mut s = type_of(v);
    if let Value::Object(m) = &mut s {
        m.insert("title".into(), json!(title));
    }
    s
}

fn type_of(v: &Value) -> Value {
    match v {
        Value::Object(m) => {
            let p: serde_json::Map<String, Value> =
                m.iter().map(|(k, x)| (k.clone(), type_of(x))).collect();
            json!({"type": "object", "properties": p})
        }
        Value::Array(a) => match a.first() {
            Some(x) => json!({"type": "array", "items": type_of(x)}),
            None => json!({"type": "array"}),
        },
        Value::Bool(_) => json!({"type": "boolean"}),
        Value::String(_) => json!({"type": "string"}),
        Value::Number(n) if n.is_u64() || n.is_i64() => json!({"type": "integer"}),
        // serde_json writes a NaN as null: still a number field.
        Value::Number(_) | Value::Null => json!({"type": "number"}),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_channels_are_the_geo_then_the_plot_ones_with_distinct_topics() {
        let c = channels();
        assert_eq!(c[0], geo::CHANNELS[0]);
        assert_eq!(c[geo::CHANNELS.len()], plots::CHANNELS[0]);
        let mut topics: Vec<_> = c.iter().map(|x| x.topic).collect();
        topics.sort();
        topics.dedup();
        assert_eq!(topics.len(), N_CHANNELS);
        for i in 0..N_CHANNELS {
            assert_eq!(channel_schema(i)["type"], "object", "channel {i}");
        }
    }

    #[test]
    fn a_schema_types_every_field_of_its_sample() {
        let s = schema_of(
            "t",
            &json!({"a": 1, "b": 0.5, "c": true, "d": "x", "e": [1.0], "f": {"g": 2}}),
        );
        assert_eq!(s["title"], "t");
        let p = &s["properties"];
        assert_eq!(p["a"]["type"], "integer");
        assert_eq!(p["b"]["type"], "number");
        assert_eq!(p["c"]["type"], "boolean");
        assert_eq!(p["d"]["type"], "string");
        assert_eq!(p["e"]["items"]["type"], "number");
        assert_eq!(p["f"]["properties"]["g"]["type"], "integer");
    }
}
