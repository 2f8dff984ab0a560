//! `LDVNAV_IPC_ROOT` / `IpcSettings::root` moves iceoryx2's files out of
//! `/tmp/iceoryx2` (which systemd's PrivateTmp hides from other services):
//! the node and service files appear under the given directory and a sample
//! still travels from a publisher to a subscriber.
use ldvnav_ipc::{node, EventPublisher, EventSubscriber, IpcSettings};
use ldvnav_types::VelocityMsg;

#[test]
fn root_path_setting_moves_iceoryx2_files() {
    let dir = tempfile::tempdir().unwrap();
    let s = |n: &str| IpcSettings {
        node_name: n.into(),
        prefix: "ldvt_root_".into(),
        root: Some(dir.path().to_string_lossy().into_owned()),
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    };
    let a = node(&s("rp-pub")).unwrap();
    let b = node(&s("rp-sub")).unwrap();
    let sub = EventSubscriber::<VelocityMsg>::new(&b, "ldvt/root", "ldvt/root/event").unwrap();
    let mut p = EventPublisher::<VelocityMsg>::new(&a, "ldvt/root", "ldvt/root/event").unwrap();
    p.publish(|seq| VelocityMsg {
        seq,
        speed_g_mps: 12.5,
        ..Default::default()
    })
    .unwrap();
    let got = sub.receive().unwrap().expect("sample");
    assert_eq!(got.speed_g_mps, 12.5);
    let files: usize = walk(dir.path());
    assert!(
        files > 0,
        "no iceoryx2 files under {}",
        dir.path().display()
    );
    println!("{files} iceoryx2 files under the configured root");
}

fn walk(p: &std::path::Path) -> usize {
    std::fs::read_dir(p)
        .map(|rd| {
            rd.filter_map(|e| e.ok())
                .map(|e| {
                    if e.path().is_dir() {
                        walk(&e.path())
                    } else {
                        1
                    }
                })
                .sum()
        })
        .unwrap_or(0)
}
