//! What /proc says of one process: CPU time, wake-ups, memory. Used by the
//! pipeline harness and the bench binaries.

/// Clock ticks per second of /proc/<pid>/stat (USER_HZ, 100 on Linux).
const CLK_TCK: f64 = 100.0;

/// CPU time `pid` has used so far, all threads (user + system), s.
pub fn cpu_s(pid: u32) -> Option<f64> {
    let st = std::fs::read_to_string(format!("/proc/{pid}/stat")).ok()?;
    // Fields after the command name (which may hold spaces) in parentheses.
    let rest = st.rsplit_once(')')?.1;
    let f: Vec<&str> = rest.split_whitespace().collect();
    let (u, s): (f64, f64) = (f.get(11)?.parse().ok()?, f.get(12)?.parse().ok()?);
    Some((u + s) / CLK_TCK)
}

/// Voluntary context switches of all threads of `pid` so far (each is a
/// sleep the process gave up the CPU for: its wake-ups).
pub fn wakeups(pid: u32) -> Option<u64> {
    let dir = std::fs::read_dir(format!("/proc/{pid}/task")).ok()?;
    let mut n = 0;
    for t in dir.flatten() {
        let st = std::fs::read_to_string(t.path().join("status")).ok()?;
        n += st
            .lines()
            .find_map(|l| l.strip_prefix("voluntary_ctxt_switches:"))
            .and_then(|v| v.trim().parse::<u64>().ok())?;
    }
    Some(n)
}

/// A kB field of /proc/<pid>/status (`VmRSS`, `VmHWM`).
pub fn status_kb(pid: u32, field: &str) -> Option<u64> {
    let st = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    st.lines()
        .find_map(|l| l.strip_prefix(field)?.strip_prefix(':'))
        .and_then(|v| v.split_whitespace().next()?.parse().ok())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_this_process() {
        let me = std::process::id();
        // Burn a little CPU so the tick count can move.
        let t0 = std::time::Instant::now();
        let mut x = 0u64;
        while t0.elapsed().as_millis() < 30 {
            x = x.wrapping_mul(6364136223846793005).wrapping_add(1);
        }
        std::hint::black_box(x);
        assert!(cpu_s(me).unwrap() > 0.0);
        assert!(status_kb(me, "VmRSS").unwrap() > 0);
        assert!(status_kb(me, "VmHWM").unwrap() >= status_kb(me, "VmRSS").unwrap());
        assert!(wakeups(me).is_some());
        assert_eq!(status_kb(me, "NoSuchField"), None);
    }
}
