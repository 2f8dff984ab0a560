//! The log written on its own thread: the receiving loop never waits on the
//! disk.
//!
//! An `fdatasync` while the machine writes back other data (a build, another
//! process's log) can take a second or more, and a `write` into a full page
//! cache is throttled as long. On loggerd's one thread that stall stops
//! the draining of the subscriptions, and a fast replay's subscriber
//! buffers (0.5 s of wall time at 10x) overflow: records lost to the disk,
//! not to the system. Here the receiving loop hands each record by value to
//! a bounded crossbeam channel and a writer thread appends, syncs and rotates;
//! a stall only fills the channel ([`QUEUE_RECORDS`], seconds of a fast
//! replay, minutes live), and only a full channel makes the loop wait as
//! before. The channel is allocated once, at start-up; a record is `Copy`,
//! so handing one over allocates nothing.
use crate::RotatingLog;
use crossbeam_channel::{bounded, Sender};
use ldvnav_log::{LogError, Record};
use std::thread::JoinHandle;

/// Records the channel holds: 4 s of a 10x replay (about 8 000 records per
/// second over all services), 2 s at 20x, 40 s live.
pub const QUEUE_RECORDS: usize = 1 << 15;

// A record by value, not boxed: boxing would allocate per record. The
// channel's slots are the size of the largest record (about 270 bytes):
// [`QUEUE_RECORDS`] of them are 9 MB, allocated (and touched) once.
#[allow(clippy::large_enum_variant)]
enum Cmd {
    Append(Record),
    /// Sync on the period, rotate on size or age, at this CLOCK_MONOTONIC ns.
    Maintain(u64),
}

/// A [`RotatingLog`] owned by a writer thread.
pub struct LogThread {
    tx: Option<Sender<Cmd>>,
    handle: Option<JoinHandle<Result<RotatingLog, LogError>>>,
    /// Most records the channel has held, sampled at each [`LogThread::maintain`].
    pub peak_queued: usize,
}

impl LogThread {
    /// Move `log` to a writer thread with a channel of `capacity` records.
    pub fn spawn(log: RotatingLog, capacity: usize) -> Result<Self, LogError> {
        let (tx, rx) = bounded::<Cmd>(capacity);
        let handle = std::thread::Builder::new()
            .name("loggerd-writer".into())
            .spawn(move || {
                let mut log = log;
                for cmd in rx {
                    match cmd {
                        Cmd::Append(r) => log.append(&r)?,
                        Cmd::Maintain(t) => log.maintain(t)?,
                    }
                }
                log.sync()?;
                Ok(log)
            })?;
        Ok(Self {
            tx: Some(tx),
            handle: Some(handle),
            peak_queued: 0,
        })
    }

    /// Hand one record to the writer (waits only while the channel is full).
    /// An error is the writer's: it stopped on it, and nothing after it is
    /// written.
    pub fn append(&mut self, r: Record) -> Result<(), LogError> {
        self.send(Cmd::Append(r))
    }

    /// Ask for the periodic work (sync, rotation) at `mono_ns`.
    pub fn maintain(&mut self, mono_ns: u64) -> Result<(), LogError> {
        self.peak_queued = self.peak_queued.max(self.queued());
        self.send(Cmd::Maintain(mono_ns))
    }

    /// Records waiting in the channel now.
    pub fn queued(&self) -> usize {
        self.tx.as_ref().map_or(0, Sender::len)
    }

    /// Write what is queued, sync, and return the log (its counts and files).
    pub fn finish(mut self) -> Result<RotatingLog, LogError> {
        self.tx = None; // the writer's loop ends once the channel is drained
        self.join()
    }

    fn send(&mut self, c: Cmd) -> Result<(), LogError> {
        if let Some(tx) = &self.tx {
            if tx.send(c).is_ok() {
                return Ok(());
            }
        }
        // The receiver is gone: the writer stopped, on an error.
        self.tx = None;
        Err(match self.join() {
            Err(e) => e,
            Ok(_) => std::io::Error::other("log writer stopped").into(),
        })
    }

    fn join(&mut self) -> Result<RotatingLog, LogError> {
        match self.handle.take() {
            Some(h) => h
                .join()
                .unwrap_or_else(|_| Err(std::io::Error::other("log writer panicked").into())),
            None => Err(std::io::Error::other("log writer already stopped").into()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::RotateConfig;
    use ldvnav_types::{NavStateMsg, SCHEMA_VERSION};
    use std::time::Duration;

    fn log(dir: &std::path::Path, max_bytes: u64) -> RotatingLog {
        RotatingLog::new(
            RotateConfig {
                dir: dir.to_path_buf(),
                fsync_period: Duration::from_millis(1),
                max_bytes,
                max_age: Duration::from_secs(3600),
                config_text: "writer test".into(),
            },
            1,
        )
        .unwrap()
    }

    fn nav(k: u64) -> Record {
        Record::Nav(NavStateMsg {
            schema: SCHEMA_VERSION,
            seq: k,
            ..Default::default()
        })
    }

    #[test]
    fn every_record_is_written_in_order_across_rotations() {
        let dir = tempfile::tempdir().unwrap();
        let mut w = LogThread::spawn(log(dir.path(), 20_000), 64).unwrap();
        for k in 0..5_000 {
            w.append(nav(k)).unwrap();
            if k % 500 == 0 {
                w.maintain(k).unwrap();
            }
        }
        let log = w.finish().unwrap();
        assert_eq!(log.records, 5_000);
        assert!(log.files.len() > 1, "rotated: {:?}", log.files);
        let mut seqs = Vec::new();
        for f in &log.files {
            let file = ldvnav_log::read_log(std::fs::File::open(f).unwrap()).unwrap();
            seqs.extend(file.records.iter().map(|r| match r {
                Record::Nav(m) => m.seq,
                other => panic!("{other:?}"),
            }));
        }
        assert_eq!(seqs, (0..5_000).collect::<Vec<_>>());
    }

    #[test]
    fn a_writer_that_failed_reports_its_error_to_the_sender() {
        let dir = tempfile::tempdir().unwrap();
        let sub = dir.path().join("log");
        // Rotation after every record, into a directory that is gone.
        let mut w = LogThread::spawn(log(&sub, 1), 4).unwrap();
        std::fs::remove_dir_all(&sub).unwrap();
        w.append(nav(0)).unwrap();
        w.maintain(2).unwrap_or(()); // the writer may already have stopped
        let mut err = None;
        for k in 1..100 {
            if let Err(e) = w.append(nav(k)) {
                err = Some(e);
                break;
            }
        }
        let e = err.expect("the rotation's error reaches the sender");
        assert!(matches!(e, LogError::Io(_)), "{e}");
        // Once stopped, every later call says so.
        assert!(w.append(nav(100)).is_err());
    }
}
