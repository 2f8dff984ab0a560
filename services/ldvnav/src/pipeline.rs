//! Running the ldv-nav processes as one system, as the demo and the
//! whole-system tests do: find (or build) the binaries, start each with the
//! system's iceoryx2 prefix, wait for its sd_notify `READY=1` on a socket of
//! our own (the same protocol systemd uses), stop with SIGTERM, collect
//! each process's stdout/stderr in the work directory.
use anyhow::{bail, Context, Result};
use std::ffi::OsStr;
use std::os::unix::net::UnixDatagram;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, ExitStatus, Stdio};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{mpsc, Arc};
use std::time::{Duration, Instant};

mod bins;
pub use bins::{Bins, BINARIES};

struct Proc {
    name: String,
    child: Child,
}

/// A running system.
pub struct System {
    bins: Bins,
    work: PathBuf,
    prefix: String,
    ready: mpsc::Receiver<()>,
    notes: Arc<Notes>,
    stop: Arc<AtomicBool>,
    reader: Option<std::thread::JoinHandle<()>>,
    notify_path: PathBuf,
    procs: Vec<Proc>,
    /// Environment of every process started from now on (`set_env`).
    env: Vec<(String, String)>,
}

/// Counts of the sd_notify messages received (all processes together).
#[derive(Debug, Default)]
pub struct Notes {
    /// `READY=1`.
    pub ready: AtomicU64,
    /// `WATCHDOG=1`.
    pub watchdog: AtomicU64,
    /// `STOPPING=1`.
    pub stopping: AtomicU64,
    /// `STATUS=...`.
    pub status: AtomicU64,
}

/// Read the notification socket all the time, as systemd does: a datagram
/// socket nobody reads fills (10 datagrams here) and then blocks the
/// senders' sd_notify calls.
fn read_notifications(
    sock: UnixDatagram,
    tx: mpsc::Sender<()>,
    notes: Arc<Notes>,
    stop: Arc<AtomicBool>,
) {
    let mut buf = [0u8; 4096];
    while !stop.load(Ordering::Relaxed) {
        if let Ok(n) = sock.recv(&mut buf) {
            for l in String::from_utf8_lossy(&buf[..n]).lines() {
                let c = match l.split_once('=').map(|x| x.0) {
                    Some("READY") => {
                        let _ = tx.send(());
                        &notes.ready
                    }
                    Some("WATCHDOG") => &notes.watchdog,
                    Some("STOPPING") => &notes.stopping,
                    Some("STATUS") => &notes.status,
                    _ => continue,
                };
                c.fetch_add(1, Ordering::Relaxed);
            }
        }
    }
}

impl System {
    /// A system under iceoryx2 prefix `prefix`, files in `work`.
    pub fn new(bins: Bins, work: &Path, prefix: &str) -> Result<Self> {
        std::fs::create_dir_all(work).with_context(|| format!("creating {}", work.display()))?;
        let notify_path = work.join("notify.sock");
        let _ = std::fs::remove_file(&notify_path);
        let notify = UnixDatagram::bind(&notify_path)
            .with_context(|| format!("binding {}", notify_path.display()))?;
        notify.set_read_timeout(Some(Duration::from_millis(100)))?;
        let (tx, ready) = mpsc::channel();
        let stop = Arc::new(AtomicBool::new(false));
        let notes = Arc::new(Notes::default());
        let (st, nt) = (stop.clone(), notes.clone());
        let reader = std::thread::spawn(move || read_notifications(notify, tx, nt, st));
        Ok(Self {
            bins,
            work: work.to_path_buf(),
            prefix: prefix.into(),
            ready,
            notes,
            stop,
            reader: Some(reader),
            notify_path,
            procs: Vec::new(),
            env: Vec::new(),
        })
    }

    /// Set `key` in the environment of every process started from now on
    /// (system-wide settings such as `LDVNAV_IPC_BUFFER`).
    pub fn set_env(&mut self, key: &str, value: &str) {
        self.env.retain(|(k, _)| k != key);
        self.env.push((key.into(), value.into()));
    }

    /// Start `bin` as `name` with `args`; with `ready`, wait for its `READY=1`.
    pub fn spawn<S: AsRef<OsStr>>(
        &mut self,
        name: &str,
        bin: &str,
        args: &[S],
        ready: bool,
    ) -> Result<()> {
        self.spawn_env(name, bin, args, &[], ready)
    }

    /// [`System::spawn`] with extra environment variables.
    pub fn spawn_env<S: AsRef<OsStr>>(
        &mut self,
        name: &str,
        bin: &str,
        args: &[S],
        env: &[(&str, &str)],
        ready: bool,
    ) -> Result<()> {
        // Old notifications (from processes not waited for) must not count.
        while self.ready.try_recv().is_ok() {}
        let out = std::fs::File::create(self.work.join(format!("{name}.out")))?;
        let err = std::fs::File::create(self.work.join(format!("{name}.err")))?;
        let child = Command::new(self.bins.path(bin))
            .args(args)
            .env("LDVNAV_IPC_PREFIX", &self.prefix)
            .env("NOTIFY_SOCKET", &self.notify_path)
            .env_remove("JOURNAL_STREAM")
            .envs(self.env.iter().map(|(k, v)| (k, v)))
            .envs(env.iter().copied())
            .stdin(Stdio::null())
            .stdout(out)
            .stderr(err)
            .spawn()
            .with_context(|| format!("starting {}", self.bins.path(bin).display()))?;
        self.procs.push(Proc {
            name: name.into(),
            child,
        });
        if ready {
            self.ready
                .recv_timeout(Duration::from_secs(30))
                .with_context(|| {
                    format!("{name} did not report READY within 30 s (see {name}.err)")
                })?;
        }
        Ok(())
    }

    fn find(&mut self, name: &str) -> Result<usize> {
        self.procs
            .iter()
            .position(|p| p.name == name)
            .with_context(|| format!("no process {name}"))
    }

    /// Wait for `name` to exit by itself.
    pub fn wait(&mut self, name: &str, timeout: Duration) -> Result<ExitStatus> {
        let i = self.find(name)?;
        let t0 = Instant::now();
        loop {
            if let Some(st) = self.procs[i].child.try_wait()? {
                self.procs.remove(i);
                return Ok(st);
            }
            if t0.elapsed() > timeout {
                bail!("{name} still running after {timeout:?}");
            }
            std::thread::sleep(Duration::from_millis(20));
        }
    }

    /// Send `sig` to `name`.
    pub fn signal(&mut self, name: &str, sig: nix::sys::signal::Signal) -> Result<()> {
        let i = self.find(name)?;
        let pid = nix::unistd::Pid::from_raw(self.procs[i].child.id() as i32);
        nix::sys::signal::kill(pid, sig).with_context(|| format!("signalling {name}"))?;
        Ok(())
    }

    /// SIGTERM and wait; it must exit by itself within `timeout`.
    pub fn stop(&mut self, name: &str, timeout: Duration) -> Result<ExitStatus> {
        self.signal(name, nix::sys::signal::Signal::SIGTERM)?;
        self.wait(name, timeout)
    }

    /// SIGKILL (a crash) and reap.
    pub fn kill9(&mut self, name: &str) -> Result<()> {
        self.signal(name, nix::sys::signal::Signal::SIGKILL)?;
        self.wait(name, Duration::from_secs(10)).map(|_| ())
    }

    /// What `name` printed on stdout.
    pub fn stdout(&self, name: &str) -> String {
        std::fs::read_to_string(self.work.join(format!("{name}.out"))).unwrap_or_default()
    }

    /// The last `n` lines `name` printed on stderr (its log).
    pub fn stderr_tail(&self, name: &str, n: usize) -> String {
        let s = std::fs::read_to_string(self.work.join(format!("{name}.err"))).unwrap_or_default();
        let lines: Vec<&str> = s.lines().collect();
        lines[lines.len().saturating_sub(n)..].join("\n")
    }

    /// sd_notify messages received so far.
    pub fn notes(&self) -> &Notes {
        &self.notes
    }

    /// Process id of the running `name`.
    pub fn pid(&self, name: &str) -> Option<u32> {
        self.procs
            .iter()
            .find(|p| p.name == name)
            .map(|p| p.child.id())
    }

    /// Resident set size of the running `name`, kB (from /proc).
    pub fn rss_kb(&self, name: &str) -> Option<u64> {
        crate::procfs::status_kb(self.pid(name)?, "VmRSS")
    }

    /// CPU time `name` has used so far (user + system), s, from /proc.
    pub fn cpu_s(&self, name: &str) -> Option<f64> {
        crate::procfs::cpu_s(self.pid(name)?)
    }

    /// Voluntary context switches of all threads of `name` so far (each is
    /// a sleep the process gave up the CPU for: its wake-ups), from /proc.
    pub fn wakeups(&self, name: &str) -> Option<u64> {
        crate::procfs::wakeups(self.pid(name)?)
    }

    /// Peak resident set size of the running `name`, kB (VmHWM).
    pub fn peak_rss_kb(&self, name: &str) -> Option<u64> {
        crate::procfs::status_kb(self.pid(name)?, "VmHWM")
    }

    /// The system's iceoryx2 prefix.
    pub fn prefix(&self) -> &str {
        &self.prefix
    }

    /// The work directory.
    pub fn work(&self) -> &Path {
        &self.work
    }
}

impl Drop for System {
    fn drop(&mut self) {
        for p in &mut self.procs {
            let _ = p.child.kill();
            let _ = p.child.wait();
        }
        self.stop.store(true, Ordering::Relaxed);
        if let Some(r) = self.reader.take() {
            let _ = r.join();
        }
        let _ = std::fs::remove_file(&self.notify_path);
        // The system's processes are gone: its prefix's segment goes too
        // (kept while another node of the prefix, e.g. a client, is alive).
        if let Ok(mut s) = ldvnav_ipc::IpcSettings::from_env("ldvnav-cleanup") {
            s.prefix = self.prefix.clone();
            if let Err(e) = ldvnav_ipc::remove_leftovers(&s) {
                eprintln!("iceoryx2 leftovers of {}: {e}", self.prefix);
            }
        }
    }
}
