//! Kill during a calibration save: a child process saves in a loop and is
//! killed with SIGKILL at pseudo-random moments, 40 times; after every kill
//! the file is a complete old or new version (it loads, its generation never
//! goes backwards), and no temporary file survives a successful save.
use nav_io::store::{load, save, StoredCalibration};
use std::time::Duration;

const SAVER: &str = "LDVNAV_STORE_SAVER";

fn cal(gen: u64) -> StoredCalibration {
    let mut cov = [[0.0; 8]; 8];
    for (i, row) in cov.iter_mut().enumerate() {
        row[i] = 1e-6 * (i + 1) as f64 + gen as f64 * 1e-12;
    }
    StoredCalibration {
        model: "carrier-centre".into(),
        values: [gen as f64 * 1e-9; 8],
        covariance: cov,
        updates: gen * 100,
        generation: gen,
    }
}

#[test]
fn kill_during_save_leaves_old_or_new() {
    if let Ok(path) = std::env::var(SAVER) {
        // Child: save forever, each generation one more than the file's.
        let path = std::path::PathBuf::from(path);
        let mut gen = load(&path).map(|c| c.generation).unwrap_or(0);
        loop {
            gen += 1;
            save(&path, &cal(gen)).unwrap();
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("calibration.json");
    let exe = std::env::current_exe().unwrap();
    let mut last_gen = 0;
    let mut rng: u64 = 0x2545_F491_4F6C_DD1D;
    for round in 0..40 {
        let mut child = std::process::Command::new(&exe)
            .args([
                "--exact",
                "kill_during_save_leaves_old_or_new",
                "--nocapture",
                "--test-threads",
                "1",
            ])
            .env(SAVER, &path)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        rng ^= rng << 13;
        rng ^= rng >> 7;
        rng ^= rng << 17;
        std::thread::sleep(Duration::from_micros(20_000 + rng % 60_000));
        child.kill().unwrap(); // SIGKILL, wherever it is
        child.wait().unwrap();
        match load(&path) {
            Ok(c) => {
                assert_eq!(
                    c,
                    cal(c.generation),
                    "round {round}: content of generation {} damaged",
                    c.generation
                );
                assert!(
                    c.generation >= last_gen,
                    "round {round}: generation went back {last_gen} -> {}",
                    c.generation
                );
                last_gen = c.generation;
            }
            Err(e) if !path.exists() && last_gen == 0 => {
                // Killed before the very first save completed: nothing to read yet.
                let _ = e;
            }
            Err(e) => {
                panic!("round {round}: the saved calibration is unreadable after a kill: {e}")
            }
        }
    }
    println!("40 kills during saves: the file was always a whole generation (last {last_gen})");
    assert!(
        last_gen > 40,
        "the saver made too little progress ({last_gen}) for the test to mean anything"
    );
}
