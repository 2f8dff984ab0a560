//! The floor of target 4: the system's wake-up pattern with no work in it.
//! Five processes of this binary stand in for the five services and move
//! messages through iceoryx2 exactly as they do (the same publishers,
//! subscribers, listeners, WaitSets, buffer sizes and rates), but decode,
//! filter, integrate and write nothing:
//! - `imu` / `ldv`: paced by `ReplayPace` like the drivers' replay, publish
//!   one sample every 5 / 10 ms and notify;
//! - `fusion`: woken by both streams; per IMU sample one `nav` message
//!   (no listener: polled), per LDV sample one `velocity` message (notified);
//! - `dr`: woken by `velocity`, drains `imu` and `nav` without listeners;
//! - `log`: woken by the raw streams, then collects for loggerd's batch
//!   (`loggerd::next_batch`, its own rule) and drains all four.
//!
//! What the real pipeline costs above this, on the same machine in the same
//! run, is the services' own work; the floor itself is this VM's price of
//! the wake-ups the latency target needs.
use driver_common::{Due, ReplayPace};
use ldvnav_ipc::{
    attach, monotonic_ns, node, wait_once, waitset, EventPublisher, EventSubscriber, IpcSettings,
    Wakeable,
};
use ldvnav_types::ImuSample;
use std::time::{Duration, Instant};

const IMU: &str = "floor/imu";
const LDV: &str = "floor/ldv";
const NAV: &str = "floor/nav";
const VEL: &str = "floor/velocity";
const EV: [&str; 4] = [
    "floor/imu/event",
    "floor/ldv/event",
    "floor/nav/event",
    "floor/velocity/event",
];
/// The roles, in the order of the services they stand in for.
pub const ROLES: [&str; 5] = ["imu", "ldv", "fusion", "dr", "log"];
/// loggerd's default batch (its rule: `loggerd::next_batch`).
const BATCH: Duration = Duration::from_millis(100);

fn msg(seq: u64) -> ImuSample {
    ImuSample {
        schema: ldvnav_types::SCHEMA_VERSION,
        flags: 0,
        seq,
        t_ns: monotonic_ns(),
        device_t_us: 0,
        device_counter: 0,
        reserved: 0,
        dt_s: 0.005,
        d_theta_rad: [0.0; 3],
        d_v_mps: [0.0; 3],
    }
}

type Sub = EventSubscriber<ImuSample>;

/// Run one role until `secs` have passed (or SIGTERM).
pub fn run(role: &str, prefix: &str, secs: f64) -> anyhow::Result<()> {
    let me = node(&IpcSettings {
        node_name: format!("floor-{role}"),
        prefix: prefix.into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })?;
    let end = Instant::now() + Duration::from_secs_f64(secs);
    let publisher = |s: &str, e: &str| EventPublisher::<ImuSample>::new(&me, s, e);
    match role {
        "imu" | "ldv" => {
            let (svc, ev, period_ns) = if role == "imu" {
                (IMU, EV[0], 5_000_000)
            } else {
                (LDV, EV[1], 10_000_000)
            };
            let mut out = publisher(svc, ev)?;
            let mut pace = ReplayPace::new(1.0, None);
            let mut t_rec = 0u64;
            let mut n = 0u64;
            while Instant::now() < end {
                match pace.due(t_rec, monotonic_ns()) {
                    Due::In(wait) => std::thread::sleep(wait),
                    Due::Now | Due::Skip => {
                        out.publish(msg)?;
                        t_rec += period_ns;
                        n += 1;
                        if n.is_multiple_of(100) {
                            out.update_connections();
                        }
                    }
                }
            }
        }
        "fusion" => {
            let imu = Sub::new(&me, IMU, EV[0])?;
            let ldv = Sub::new(&me, LDV, EV[1])?;
            let mut nav = publisher(NAV, EV[2])?;
            let mut vel = publisher(VEL, EV[3])?;
            let ws = waitset()?;
            let g = [attach(&ws, &imu)?, attach(&ws, &ldv)?];
            let att: [(&_, &dyn Wakeable); 2] = [(&g[0], &imu), (&g[1], &ldv)];
            let mut n = 0u64;
            while Instant::now() < end && wait_once(&ws, &att, Duration::from_millis(100)) {
                while imu.receive()?.is_some() {
                    nav.publish(msg)?;
                }
                while ldv.receive()?.is_some() {
                    vel.publish(msg)?;
                }
                n += 1;
                if n.is_multiple_of(100) {
                    nav.update_connections();
                    vel.update_connections();
                }
            }
        }
        "dr" => {
            let vel = Sub::new(&me, VEL, EV[3])?;
            let imu = Sub::polling(&me, IMU)?;
            let nav = Sub::polling(&me, NAV)?;
            let ws = waitset()?;
            let g = attach(&ws, &vel)?;
            let att: [(&_, &dyn Wakeable); 1] = [(&g, &vel)];
            while Instant::now() < end && wait_once(&ws, &att, Duration::from_millis(200)) {
                for s in [&imu, &nav, &vel] {
                    while s.receive()?.is_some() {}
                }
            }
        }
        "log" => {
            let imu = Sub::new(&me, IMU, EV[0])?;
            let ldv = Sub::new(&me, LDV, EV[1])?;
            let nav = Sub::polling(&me, NAV)?;
            let vel = Sub::polling(&me, VEL)?;
            let ws = waitset()?;
            let g = [attach(&ws, &imu)?, attach(&ws, &ldv)?];
            let att: [(&_, &dyn Wakeable); 2] = [(&g[0], &imu), (&g[1], &ldv)];
            let mut last = Instant::now();
            while Instant::now() < end && wait_once(&ws, &att, Duration::from_millis(200)) {
                let mut most = 0u64;
                for s in [&imu, &ldv, &nav, &vel] {
                    let mut k = 0;
                    while s.receive()?.is_some() {
                        k += 1;
                    }
                    most = most.max(k);
                }
                let now = Instant::now();
                let batch = loggerd::next_batch(most, now - last, BATCH);
                last = now;
                if me.wait(batch).is_err() {
                    break;
                }
            }
        }
        other => anyhow::bail!("unknown floor role {other}"),
    }
    Ok(())
}
