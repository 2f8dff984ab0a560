//! Finding the system's binaries, and building them when they are missing
//! or older than their libraries.
use anyhow::{bail, Context, Result};
use std::path::{Path, PathBuf};
use std::process::Command;

/// The process binaries of the system.
pub const BINARIES: [&str; 7] = [
    "imu-can-driver",
    "ldv-serial-driver",
    "fusiond",
    "deadreckond",
    "loggerd",
    "ldvnav-foxglove",
    "can-speed-driver",
];
/// The package of each of [`BINARIES`].
const PACKAGES: [&str; 7] = [
    "imu-can",
    "ldv-serial",
    "fusiond",
    "deadreckond",
    "loggerd",
    "ldvnav-foxglove",
    "can-speed",
];

/// Where the binaries are.
#[derive(Debug, Clone)]
pub struct Bins {
    dir: PathBuf,
}

impl Bins {
    /// Next to this executable (or its parent, for test binaries in `deps/`);
    /// if missing, built with the cargo that built us, in the same profile.
    pub fn locate() -> Result<Self> {
        let exe = std::env::current_exe().context("current executable")?;
        let dirs: Vec<PathBuf> = exe
            .ancestors()
            .skip(1)
            .take(2)
            .map(Path::to_path_buf)
            .collect();
        let found = |d: &Path| BINARIES.iter().all(|b| d.join(b).is_file());
        if let Some(d) = dirs.iter().find(|d| found(d)) {
            let stale = stale_binaries(d);
            if stale.is_empty() {
                return Ok(Self { dir: d.clone() });
            }
            // A test run of one package builds its libraries, not the other
            // packages' binaries: a process built before a change would run
            // the old code beside the new library (an in-process replay then
            // "differs" from the live system for no reason of its own).
            eprintln!(
                "{} older than their libraries: rebuilding",
                stale.join(", ")
            );
        }
        // target/<profile>/ldvnav, target/<profile>/deps/test-binary or
        // target/<profile>/examples/bench.
        let profile_dir = dirs
            .iter()
            .find(|d| {
                !matches!(
                    d.file_name().and_then(|n| n.to_str()),
                    Some("deps" | "examples")
                )
            })
            .context("no target directory")?
            .clone();
        let profile = profile_dir
            .file_name()
            .and_then(|n| n.to_str())
            .map(|p| if p == "debug" { "dev" } else { p })
            .context("profile directory name")?
            .to_string();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        eprintln!("building the system's processes ({profile} profile) ...");
        let mut cmd = Command::new(&cargo);
        // The whole workspace's binaries, as scripts/demo.sh builds them: a
        // package selection would resolve other features and build most
        // crates a second time.
        cmd.args(["build", "--profile", &profile, "--workspace", "--bins"]);
        if let Some(target) = profile_dir.parent() {
            cmd.arg("--target-dir").arg(target);
        }
        let st = cmd.status().with_context(|| format!("running {cargo}"))?;
        if !st.success() || !found(&profile_dir) {
            bail!(
                "the process binaries are missing from {}; build them with `cargo build --release --workspace --bins`",
                profile_dir.display()
            );
        }
        Ok(Self { dir: profile_dir })
    }

    /// Path of one binary.
    pub fn path(&self, name: &str) -> PathBuf {
        self.dir.join(name)
    }
}

/// The binaries in `dir` older than the newest build of their package's
/// library (`deps/lib<package>-*.rlib`): built before the library changed.
fn stale_binaries(dir: &Path) -> Vec<&'static str> {
    let modified = |p: &Path| std::fs::metadata(p).and_then(|m| m.modified()).ok();
    let libs: Vec<(String, std::time::SystemTime)> = std::fs::read_dir(dir.join("deps"))
        .into_iter()
        .flatten()
        .flatten()
        .filter_map(|e| {
            let name = e.file_name().into_string().ok()?;
            let lib = name.strip_prefix("lib")?.strip_suffix(".rlib")?;
            let (pkg, _hash) = lib.rsplit_once('-')?;
            Some((pkg.to_string(), modified(&e.path())?))
        })
        .collect();
    BINARIES
        .iter()
        .zip(PACKAGES)
        .filter(|(bin, pkg)| {
            let pkg = pkg.replace('-', "_");
            let newest_lib = libs.iter().filter(|(p, _)| *p == pkg).map(|x| x.1).max();
            matches!((newest_lib, modified(&dir.join(bin))), (Some(l), Some(b)) if l > b)
        })
        .map(|(bin, _)| *bin)
        .collect()
}
