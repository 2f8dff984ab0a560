//! # ldvnav-daemon: what every ldv-nav process does as a systemd service: log to the journal
//! when systemd started it (stderr otherwise, or when no journald answers),
//! and speak the sd_notify protocol (READY, WATCHDOG, STOPPING, STATUS).
//! Outside systemd `NOTIFY_SOCKET` is unset and the notifications are no-ops.
#![forbid(unsafe_code)]
use std::time::{Duration, Instant};
use tracing_subscriber::prelude::*;

/// Initialise `tracing` (filter from `RUST_LOG`, default `info`).
pub fn init_logging() {
    let filter = tracing_subscriber::EnvFilter::try_from_default_env()
        .unwrap_or_else(|_| tracing_subscriber::EnvFilter::new("info"));
    // systemd sets JOURNAL_STREAM for services whose stderr goes to the journal.
    if std::env::var_os("JOURNAL_STREAM").is_some() {
        match tracing_journald::layer() {
            Ok(j) => {
                // syslog's levels, not the crate's default (INFO as notice):
                // routine lines are info (6), DEBUG and TRACE are debug (7),
                // so `journalctl -p notice` shows only what needs a look.
                let j = j.with_priority_mappings(tracing_journald::PriorityMappings {
                    error: tracing_journald::Priority::Error,
                    warn: tracing_journald::Priority::Warning,
                    info: tracing_journald::Priority::Informational,
                    debug: tracing_journald::Priority::Debug,
                    trace: tracing_journald::Priority::Debug,
                });
                tracing_subscriber::registry().with(filter).with(j).init();
                return;
            }
            Err(e) => eprintln!("journald unavailable ({e}); logging to stderr"),
        }
    }
    tracing_subscriber::fmt()
        .with_writer(std::io::stderr)
        .with_env_filter(filter)
        .init();
}

/// sd_notify state of one process.
pub struct SystemdNotifier {
    watchdog: Option<Duration>,
    last_ping: Instant,
}

impl Default for SystemdNotifier {
    fn default() -> Self {
        Self::new()
    }
}

impl SystemdNotifier {
    /// Read the watchdog interval systemd gave us (if any).
    pub fn new() -> Self {
        Self {
            watchdog: sd_notify::watchdog_enabled(),
            last_ping: Instant::now(),
        }
    }

    /// Start-up finished.
    pub fn ready(&self) {
        if let Err(e) = sd_notify::notify(&[sd_notify::NotifyState::Ready]) {
            tracing::warn!("sd_notify READY: {e}");
        }
    }

    /// Ping the watchdog at half its interval; call from the main loop.
    pub fn ping(&mut self) {
        if let Some(w) = self.watchdog {
            if self.last_ping.elapsed() >= w / 2 {
                self.last_ping = Instant::now();
                let _ = sd_notify::notify(&[sd_notify::NotifyState::Watchdog]);
            }
        }
    }

    /// A one-line status for `systemctl status`.
    pub fn status(&self, s: &str) {
        let _ = sd_notify::notify(&[sd_notify::NotifyState::Status(s)]);
    }

    /// Shutting down.
    pub fn stopping(&self) {
        let _ = sd_notify::notify(&[sd_notify::NotifyState::Stopping]);
    }

    /// The watchdog interval, if enabled.
    pub fn watchdog(&self) -> Option<Duration> {
        self.watchdog
    }
}
