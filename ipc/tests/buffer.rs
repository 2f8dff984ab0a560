//! `LDVNAV_IPC_BUFFER` / `IpcSettings::buffer`: how many samples a stalled
//! subscriber can fall behind before it loses its oldest ones. The setting
//! reaches both sides of a service, a process asking for more than the
//! service was created with cannot open it, and a bad value names the field.
use ldvnav_ipc::{node, EventPublisher, EventSubscriber, IpcSettings, SUBSCRIBER_BUFFER};
use ldvnav_types::VelocityMsg;

fn settings(name: &str, prefix: &str, buffer: usize) -> IpcSettings {
    IpcSettings {
        node_name: name.into(),
        prefix: prefix.into(),
        root: None,
        backpressure: false,
        buffer,
    }
}

/// Publish `n` samples to a subscriber that reads none until the end;
/// returns (received, lost by sequence number).
fn burst(prefix: &str, buffer: usize, n: u64) -> (u64, u64) {
    let a = node(&settings("buf-pub", prefix, buffer)).unwrap();
    let b = node(&settings("buf-sub", prefix, buffer)).unwrap();
    let sub = EventSubscriber::<VelocityMsg>::new(&b, "ldvt/buf", "ldvt/buf/event").unwrap();
    let mut p = EventPublisher::<VelocityMsg>::new(&a, "ldvt/buf", "ldvt/buf/event").unwrap();
    // A first sample read, so that later losses show as a sequence gap.
    p.publish(|seq| VelocityMsg {
        seq,
        ..Default::default()
    })
    .unwrap();
    assert!(sub.receive().unwrap().is_some());
    for _ in 0..n {
        p.publish(|seq| VelocityMsg {
            seq,
            ..Default::default()
        })
        .unwrap();
    }
    let mut got = 0;
    while sub.receive().unwrap().is_some() {
        got += 1;
    }
    (got, sub.seq().lost)
}

#[test]
fn a_larger_buffer_rides_out_a_longer_stall() {
    let (got, lost) = burst("ldvt_buf400_", SUBSCRIBER_BUFFER, 1500);
    assert_eq!((got, lost), (SUBSCRIBER_BUFFER as u64, 1500 - 400));
    let (got, lost) = burst("ldvt_buf2000_", 2000, 1500);
    assert_eq!((got, lost), (1500, 0));
}

#[test]
fn a_process_asking_for_more_than_the_service_holds_cannot_open_it() {
    let prefix = "ldvt_bufmix_";
    let a = node(&settings("mix-pub", prefix, SUBSCRIBER_BUFFER)).unwrap();
    let _p = EventPublisher::<VelocityMsg>::new(&a, "ldvt/mix", "ldvt/mix/event").unwrap();
    let b = node(&settings("mix-sub", prefix, 2000)).unwrap();
    let e = EventSubscriber::<VelocityMsg>::new(&b, "ldvt/mix", "ldvt/mix/event")
        .err()
        .expect("opened a 400-sample service asking for 2000");
    println!("as expected: {e}");
    // Asking for less than the service holds is fine (a default client on a
    // replay system with larger buffers).
    let c = node(&settings("mix-small", prefix, 100)).unwrap();
    assert!(EventSubscriber::<VelocityMsg>::new(&c, "ldvt/mix", "ldvt/mix/event").is_ok());
}

#[test]
fn the_environment_sets_it_and_a_bad_value_names_the_field() {
    // The only test of this binary that touches the environment.
    std::env::set_var("LDVNAV_IPC_BUFFER", "2000");
    assert_eq!(IpcSettings::from_env("x").unwrap().buffer, 2000);
    std::env::remove_var("LDVNAV_IPC_BUFFER");
    assert_eq!(
        IpcSettings::from_env("x").unwrap().buffer,
        SUBSCRIBER_BUFFER
    );
    for bad in ["0", "15", "20001", "many", "-5", "4e3"] {
        std::env::set_var("LDVNAV_IPC_BUFFER", bad);
        let e = IpcSettings::from_env("x").unwrap_err().to_string();
        assert!(
            e.contains("LDVNAV_IPC_BUFFER") && e.contains(bad),
            "{bad}: {e}"
        );
    }
    std::env::remove_var("LDVNAV_IPC_BUFFER");
    let e = node(&settings("x", "ldvt_bufbad_", 3))
        .err()
        .unwrap()
        .to_string();
    assert!(e.contains("ipc.buffer"), "{e}");
}
