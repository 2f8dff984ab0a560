//! # ldvnav-foxglove: the live view of ldv-nav in Foxglove
//!
//! The bridge's logic without its I/O (docs/services.md, "Foxglove"): the
//! settings and their checks, the wall time of a message, the forwarding of
//! records through [`ldvnav_views::Views`] to the channels a viewer has
//! subscribed, with counts, the polling period, and the protocol's two
//! names ([`subprotocol`]). `main.rs` is the shell: iceoryx2 polling
//! subscribers in, the Foxglove SDK's WebSocket server out.
#![forbid(unsafe_code)]
pub mod subprotocol;

use ldvnav_log::Record;
use ldvnav_views::{Views, N_CHANNELS};
use std::net::IpAddr;
use std::time::Duration;
use thiserror::Error;

/// The one error type of the bridge library.
#[derive(Debug, Error)]
pub enum BridgeError {
    /// A setting is out of its range; names the option.
    #[error("invalid {field}: {reason}")]
    Config {
        /// The command-line option.
        field: &'static str,
        /// Why.
        reason: String,
    },
}

/// What the bridge serves and how often it looks.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// Address to listen on (an IP address; the default serves this host only).
    pub host: String,
    /// TCP port (0: any free one, printed at start).
    pub port: u16,
    /// Most messages per second of each position, pose, velocity and
    /// calibration channel, Hz.
    pub rate_hz: f64,
    /// Subscriptions drained this often, ms. Always, data or not: a wait
    /// longer than a subscriber's buffer lasts at the stream's rate would
    /// lose samples the moment data flows again (at 20x replay the
    /// buffers hold 0.5 s), and 20 wake-ups a second cost next to nothing.
    pub poll_ms: u64,
}

/// Highest view rate: the navigation messages' own 200 Hz.
pub const MAX_RATE_HZ: f64 = 200.0;

impl Settings {
    /// Each setting in its range, or the option that is not.
    pub fn check(&self) -> Result<(), BridgeError> {
        let bad = |field, reason: String| Err(BridgeError::Config { field, reason });
        if self.host.parse::<IpAddr>().is_err() {
            return bad("--host", format!("'{}' is not an IP address", self.host));
        }
        if !(self.rate_hz.is_finite() && self.rate_hz > 0.0 && self.rate_hz <= MAX_RATE_HZ) {
            return bad(
                "--rate-hz",
                format!("{} must be in (0, {MAX_RATE_HZ}]", self.rate_hz),
            );
        }
        // A subscriber holds 2 s of 200 Hz data by default: polling must
        // come well within it, or samples are lost (or, under back-pressure,
        // publishers wait).
        if !(1..=500).contains(&self.poll_ms) {
            return bad("--poll-ms", format!("{} must be in 1..=500", self.poll_ms));
        }
        Ok(())
    }

    /// The wait between polls.
    pub fn poll(&self) -> Duration {
        Duration::from_millis(self.poll_ms)
    }
}

/// Wall time (ns since the Unix epoch) of a CLOCK_MONOTONIC `t_ns`, given
/// both clocks read now; 0 stays 0 (no publication time).
pub fn wall_ns(t_ns: u64, mono_now_ns: u64, wall_now_ns: u64) -> u64 {
    if t_ns == 0 {
        return 0;
    }
    if t_ns <= mono_now_ns {
        wall_now_ns.saturating_sub(mono_now_ns - t_ns)
    } else {
        wall_now_ns.saturating_add(t_ns - mono_now_ns)
    }
}

/// Records through the views to the channels, with counts.
#[derive(Debug, Clone)]
pub struct Forwarder {
    views: Views,
    /// Records pushed.
    pub records: u64,
    /// Messages sent per channel ([`ldvnav_views::channels`] order).
    pub sent: [u64; N_CHANNELS],
    /// Messages not sent per channel because no viewer subscribed it.
    pub unwatched: [u64; N_CHANNELS],
}

impl Forwarder {
    /// Channels at most `rate_hz` each.
    pub fn new(rate_hz: f64) -> Self {
        Self {
            views: Views::new(rate_hz),
            records: 0,
            sent: [0; N_CHANNELS],
            unwatched: [0; N_CHANNELS],
        }
    }

    /// The views of `r` stamped `wall_ns`: each sent as JSON with
    /// `send(channel, bytes, wall_ns)` when `watched(channel)`, else only
    /// counted (no encoding for nobody).
    pub fn push(
        &mut self,
        r: &Record,
        wall_ns: u64,
        watched: impl Fn(usize) -> bool,
        mut send: impl FnMut(usize, &[u8], u64),
    ) {
        self.records += 1;
        for (c, v) in self.views.push(r, wall_ns) {
            if watched(c) {
                send(c, &serde_json::to_vec(&v).unwrap_or_default(), wall_ns);
                self.sent[c] += 1;
            } else {
                self.unwatched[c] += 1;
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ldvnav_types::{nav_flags, NavStateMsg};

    fn settings() -> Settings {
        Settings {
            host: "127.0.0.1".into(),
            port: 0,
            rate_hz: 10.0,
            poll_ms: 50,
        }
    }

    #[test]
    fn a_bad_setting_names_its_option() {
        assert!(settings().check().is_ok());
        type Spoil = fn(&mut Settings);
        let cases: [(&str, Spoil); 5] = [
            ("--host", |s| s.host = "localhost:80".into()),
            ("--rate-hz", |s| s.rate_hz = f64::NAN),
            ("--rate-hz", |s| s.rate_hz = 0.0),
            ("--poll-ms", |s| s.poll_ms = 0),
            ("--poll-ms", |s| s.poll_ms = 501),
        ];
        for (field, f) in cases {
            let mut s = settings();
            f(&mut s);
            let e = s.check().unwrap_err().to_string();
            assert!(e.contains(field), "{e}");
        }
    }

    #[test]
    fn wall_time_follows_the_monotonic_clock() {
        assert_eq!(wall_ns(900, 1000, 5000), 4900);
        assert_eq!(wall_ns(1100, 1000, 5000), 5100);
        assert_eq!(wall_ns(0, 1000, 5000), 0);
    }

    #[test]
    fn only_watched_channels_are_encoded_and_sent() {
        let mut f = Forwarder::new(10.0);
        let nav = |t_ms: u64| {
            Record::Nav(NavStateMsg {
                flags: nav_flags::ALIGNED,
                t_nav_us: t_ms * 1000,
                lat_rad: 0.5,
                lon_rad: 2.0,
                ..Default::default()
            })
        };
        let mut got = Vec::new();
        // The location (0) is watched, the pose (2) is not.
        for k in 0..20 {
            f.push(
                &nav(k * 5),
                7,
                |c| c == 0,
                |c, b, t| got.push((c, b.to_vec(), t)),
            );
        }
        assert_eq!(f.records, 20);
        assert_eq!(f.sent[0], 1, "100 ms of 200 Hz at 10 Hz");
        assert_eq!(f.unwatched[2], 1);
        assert_eq!(f.sent[2], 0);
        let v: serde_json::Value = serde_json::from_slice(&got[0].1).unwrap();
        assert_eq!(v["latitude"].as_f64().unwrap(), 0.5f64.to_degrees());
        assert_eq!(got[0].2, 7);
    }
}
