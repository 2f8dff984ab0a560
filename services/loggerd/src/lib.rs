//! # loggerd: the rotating, crash-tolerant log writer
//!
//! Files `ldvnav-<unix start s>-<index>.ldvlog` in one directory, each a
//! complete `ldvnav-log` file (header first). Data is flushed and
//! `fdatasync`ed every `fsync_period`, so a crash or power cut loses at most
//! that much (and what the writer thread's channel holds, [`writer`]); a file
//! cut off mid-record is read up to the last whole record.
//! A new file starts when the current one exceeds `max_bytes` or `max_age`.
#![forbid(unsafe_code)]

pub mod export;
pub mod writer;

/// A batch is cut short so that no stream brings more samples than this
/// into it (a quarter of a subscriber's default 400-sample buffer).
pub const BATCH_SAMPLES: f64 = 100.0;

/// The next batch after `most` samples of the busiest stream came in
/// `since`: `max_batch`, shortened so that at that rate it brings at most
/// [`BATCH_SAMPLES`] of one stream.
pub fn next_batch(most: u64, since: Duration, max_batch: Duration) -> Duration {
    let rate = most as f64 / since.as_secs_f64().max(1e-6);
    if rate > 0.0 {
        max_batch.min(Duration::from_secs_f64(BATCH_SAMPLES / rate))
    } else {
        max_batch
    }
}
use ldvnav_log::{Header, LogError, LogWriter, Record};
use std::fs::File;
use std::io::{BufWriter, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Rotation and durability settings.
#[derive(Debug, Clone)]
pub struct RotateConfig {
    /// Directory of the log files.
    pub dir: PathBuf,
    /// fsync period.
    pub fsync_period: Duration,
    /// Rotate after this many bytes.
    pub max_bytes: u64,
    /// Rotate after this long.
    pub max_age: Duration,
    /// Header configuration text.
    pub config_text: String,
}

/// A `Write` that counts bytes and keeps the file for fsync.
struct Counting {
    w: BufWriter<File>,
    n: u64,
}

impl Write for Counting {
    fn write(&mut self, b: &[u8]) -> std::io::Result<usize> {
        let k = self.w.write(b)?;
        self.n += k as u64;
        Ok(k)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.w.flush()
    }
}

/// The rotating writer.
pub struct RotatingLog {
    cfg: RotateConfig,
    cur: LogWriter<Counting>,
    path: PathBuf,
    opened: Instant,
    last_sync: Instant,
    index: u32,
    start_unix_s: u64,
    /// Records written in total.
    pub records: u64,
    /// Files written (closed and current).
    pub files: Vec<PathBuf>,
}

fn open(
    cfg: &RotateConfig,
    start_unix_s: u64,
    index: &mut u32,
    mono_ns: u64,
    unix_ns: u64,
) -> Result<(LogWriter<Counting>, PathBuf), LogError> {
    // Never truncate an existing file (a logger restarted within the same
    // second): take the next index. rw for the logger, r for its group
    // (the exporter), nobody else.
    let (f, path) = loop {
        let path = cfg
            .dir
            .join(format!("ldvnav-{start_unix_s}-{:04}.ldvlog", *index));
        match std::fs::OpenOptions::new()
            .write(true)
            .create_new(true)
            .mode(0o640)
            .open(&path)
        {
            Ok(f) => break (f, path),
            Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => *index += 1,
            Err(e) => return Err(e.into()),
        }
    };
    let w = LogWriter::new(
        Counting {
            w: BufWriter::with_capacity(1 << 16, f),
            n: 0,
        },
        &Header {
            schema_version: ldvnav_types::SCHEMA_VERSION,
            config: cfg.config_text.clone(),
            start_mono_ns: mono_ns,
            start_unix_ns: unix_ns,
        },
    )?;
    // The file's directory entry must survive a crash too.
    File::open(&cfg.dir)?.sync_all()?;
    Ok((w, path))
}

fn unix_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_nanos() as u64)
}

impl RotatingLog {
    /// Create the directory if needed and open the first file.
    pub fn new(cfg: RotateConfig, mono_ns: u64) -> Result<Self, LogError> {
        std::fs::create_dir_all(&cfg.dir)?;
        let un = unix_ns();
        let start_unix_s = un / 1_000_000_000;
        let mut index = 0;
        let (cur, path) = open(&cfg, start_unix_s, &mut index, mono_ns, un)?;
        Ok(Self {
            cfg,
            cur,
            files: vec![path.clone()],
            path,
            opened: Instant::now(),
            last_sync: Instant::now(),
            index,
            start_unix_s,
            records: 0,
        })
    }

    /// Append one record (buffered; durable at the next sync).
    pub fn append(&mut self, r: &Record) -> Result<(), LogError> {
        self.cur.append(r)?;
        self.records += 1;
        Ok(())
    }

    /// Flush and fdatasync the current file.
    pub fn sync(&mut self) -> Result<(), LogError> {
        self.cur.flush()?;
        self.cur.get_mut().w.get_ref().sync_data()?;
        self.last_sync = Instant::now();
        Ok(())
    }

    /// Periodic work: sync on the period, rotate on size or age.
    pub fn maintain(&mut self, mono_ns: u64) -> Result<(), LogError> {
        if self.last_sync.elapsed() >= self.cfg.fsync_period {
            self.sync()?;
        }
        if self.cur.get_mut().n >= self.cfg.max_bytes || self.opened.elapsed() >= self.cfg.max_age {
            self.sync()?;
            self.index += 1;
            let (w, p) = open(
                &self.cfg,
                self.start_unix_s,
                &mut self.index,
                mono_ns,
                unix_ns(),
            )?;
            self.cur = w;
            self.path = p.clone();
            self.files.push(p);
            self.opened = Instant::now();
            tracing::info!("log rotated to {}", self.path.display());
        }
        Ok(())
    }

    /// The current file.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

#[cfg(test)]
mod batch_tests {
    use super::*;

    #[test]
    fn a_fast_stream_shortens_the_batch() {
        let max = Duration::from_millis(100);
        // Idle or slow (1x, 200 Hz: 20 samples in 100 ms): the whole batch.
        assert_eq!(next_batch(0, max, max), max);
        assert_eq!(next_batch(20, max, max), max);
        // 50x (10 kHz): 100 samples take 10 ms.
        let b = next_batch(1000, max, max);
        assert!((b.as_secs_f64() - 0.010).abs() < 1e-9, "{b:?}");
    }
}
