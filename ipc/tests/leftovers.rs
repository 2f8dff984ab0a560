//! A system's prefix leaves nothing in /dev/shm once its last node is gone,
//! and nothing is removed while one is alive.
use ldvnav_ipc::{node, remove_leftovers, EventPublisher, IpcSettings, Leftovers};
use ldvnav_types::VelocityMsg;

fn shm_files(prefix: &str) -> Vec<String> {
    std::fs::read_dir("/dev/shm")
        .unwrap()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.starts_with(prefix))
        .collect()
}

#[test]
fn the_global_management_segment_goes_with_the_last_node() {
    let prefix = format!("ldvt_left{}_", std::process::id());
    let s = |n: &str| IpcSettings {
        node_name: n.into(),
        prefix: prefix.clone(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    };
    let a = node(&s("left-a")).unwrap();
    let mut p = EventPublisher::<VelocityMsg>::new(&a, "ldvt/left", "ldvt/left/event").unwrap();
    p.publish(|seq| VelocityMsg {
        seq,
        ..Default::default()
    })
    .unwrap();
    let b = node(&s("left-b")).unwrap();
    // Alive: nothing is touched.
    let r = remove_leftovers(&s("cleanup")).unwrap();
    assert_eq!(
        r,
        Leftovers {
            alive: 2,
            ..Default::default()
        }
    );
    assert!(
        shm_files(&prefix)
            .iter()
            .any(|f| f.ends_with(".global_mgmt")),
        "{:?}",
        shm_files(&prefix)
    );
    drop(p);
    drop(a);
    // One node still alive.
    assert_eq!(remove_leftovers(&s("cleanup")).unwrap().alive, 1);
    drop(b);
    // Each node removed its own resources; the prefix's segment stayed.
    let before = shm_files(&prefix);
    assert_eq!(before.len(), 1, "{before:?}");
    let r = remove_leftovers(&s("cleanup")).unwrap();
    assert_eq!(r.files_removed, 1, "{r:?}");
    assert!(shm_files(&prefix).is_empty(), "{:?}", shm_files(&prefix));
    // The shared default prefix is never cleaned.
    let mut shared = s("cleanup");
    shared.prefix = ldvnav_ipc::SHARED_PREFIX.into();
    assert_eq!(remove_leftovers(&shared).unwrap(), Leftovers::default());
}
