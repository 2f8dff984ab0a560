//! The client counts losses from sequence gaps and `latest` returns the newest.
use ldvnav_client::Client;
use ldvnav_ipc::{EventPublisher, IpcSettings, SUBSCRIBER_BUFFER};
use ldvnav_types::{LdvSample, SCHEMA_VERSION};

fn sample(seq: u64) -> LdvSample {
    LdvSample {
        schema: SCHEMA_VERSION,
        flags: 1,
        seq,
        t_ns: seq,
        device_t_us: 0,
        device_counter: seq as u32,
        device_status: 1,
        speed_mps: seq as f64,
    }
}

#[test]
fn subscribe_latest_and_losses() {
    let s = IpcSettings {
        node_name: "client-test".into(),
        prefix: "ldvt_client_".into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    };
    let client = Client::with_settings(&s).unwrap();
    let mut sub = client.subscribe::<LdvSample>().unwrap();
    let pn = ldvnav_ipc::node(&IpcSettings {
        node_name: "client-test-pub".into(),
        prefix: "ldvt_client_".into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    let mut publ = EventPublisher::<LdvSample>::open(&pn).unwrap();
    for _ in 0..10 {
        publ.publish(sample).unwrap();
    }
    assert_eq!(sub.latest().unwrap().map(|x| x.seq), Some(9));
    assert_eq!((sub.received(), sub.lost()), (10, 0));
    // A reader that falls behind by more than its buffer loses the oldest samples.
    let burst = SUBSCRIBER_BUFFER as u64 + 100;
    for _ in 0..burst {
        publ.publish(sample).unwrap();
    }
    let newest = sub.latest().unwrap().unwrap();
    assert_eq!(newest.seq, 10 + burst - 1);
    assert_eq!(sub.lost(), 100, "received {}", sub.received());
    assert_eq!(sub.received(), 10 + SUBSCRIBER_BUFFER as u64);
}
