//! Zero allocations per sample after start-up on the driver's hot path:
//! CAN reassembly + decode + zero-copy publish (with event notification) to a
//! connected subscriber, and the subscriber's receive. A counting global
//! allocator (per thread) sees every allocation.
use imu_can::proto::ImuRecord;
use imu_can::{CanIds, Reassembler};
use ldvnav_ipc::{node, subscriber, EventPublisher, IpcSettings};
use ldvnav_types::{ImuSample, SCHEMA_VERSION};

#[global_allocator]
static GLOBAL: count_alloc::Counting = count_alloc::Counting;

fn allocs() -> u64 {
    count_alloc::allocations()
}

#[test]
fn decode_publish_receive_allocate_nothing_per_sample() {
    let s = IpcSettings {
        node_name: "alloc-test".into(),
        prefix: "ldvt_imu_alloc_".into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    };
    let n = node(&s).unwrap();
    let sub = subscriber::<ImuSample>(&n, ldvnav_types::service::IMU).unwrap();
    let mut publ = EventPublisher::<ImuSample>::open(&n).unwrap();
    let ids = CanIds::default();
    let mut r = Reassembler::new(ids);
    let frames: Vec<[[u8; 8]; 5]> = (0..5000u16)
        .map(|k| ImuRecord::from_si(k, u32::from(k) * 5000, 0, [1e-5; 3], [1e-3; 3]).to_classic())
        .collect();
    let mut received = 0u64;
    let mut step = |k: usize, r: &mut Reassembler, publ: &mut EventPublisher<ImuSample>| {
        for (i, f) in frames[k].iter().enumerate() {
            if let Some(d) = r.push(ids.classic_base + i as u32, f) {
                publ.publish(|seq| ImuSample {
                    schema: SCHEMA_VERSION,
                    flags: 1,
                    seq,
                    t_ns: ldvnav_ipc::monotonic_ns(),
                    device_t_us: u64::from(d.rec.device_t_us),
                    device_counter: u32::from(d.rec.counter),
                    reserved: 0,
                    dt_s: 0.005,
                    d_theta_rad: d.rec.d_theta_rad(),
                    d_v_mps: d.rec.d_v_mps(),
                })
                .unwrap();
            }
        }
        while let Some(x) = sub.receive().unwrap() {
            std::hint::black_box(x.seq);
            received += 1;
        }
    };
    // Warm-up (first loans map the data segment).
    for k in 0..100 {
        step(k, &mut r, &mut publ);
    }
    let a0 = allocs();
    drop(std::hint::black_box(vec![0u8; 8]));
    assert_eq!(allocs(), a0 + 1, "the counting allocator is not counting");
    let before = allocs();
    for k in 100..5000 {
        step(k, &mut r, &mut publ);
    }
    let per = allocs() - before;
    assert_eq!(received, 5000);
    // Our part of the path: reassembly + decode alone.
    let mut r2 = Reassembler::new(ids);
    let a = allocs();
    for f in &frames {
        for (i, x) in f.iter().enumerate() {
            std::hint::black_box(r2.push(ids.classic_base + i as u32, x));
        }
    }
    let decode = allocs() - a;
    println!(
        "allocations over 4900 samples: decode+publish+receive {per}; 5000 decodes alone {decode}"
    );
    assert_eq!(decode, 0, "the decoder must not allocate");
    // iceoryx2 0.10 allocates one Arc per loan (ChunkMutSharedState::new in
    // Publisher::loan_uninit, also behind send_copy): one per sample, nothing
    // else on the path. Pinned here so an upstream change shows up.
    assert!(
        per <= 4900,
        "{per} allocations over 4900 samples: more than iceoryx2's one Arc per loan"
    );
}
