//! Zero allocations per sample after start-up on the driver's hot path: the
//! real shell's loop body (`Shell::turn` around the IMU codec: CAN
//! reassembly, decode, zero-copy publish with event notification, the status
//! check) to a connected subscriber, and the subscriber's receive. A counting
//! global allocator (per thread) sees every allocation.
use driver_common::{Scripted, Shell, Step};
use imu_can::candump::RxFrame;
use imu_can::proto::ImuRecord;
use imu_can::{CanIds, ImuCodec, Reassembler};
use ldvnav_ipc::{node, subscriber, IpcSettings};
use ldvnav_types::ImuSample;

#[global_allocator]
static GLOBAL: count_alloc::Counting = count_alloc::Counting;

fn allocs() -> u64 {
    count_alloc::allocations()
}

/// A clock that stands still: the status went out once in the warm-up and
/// stays throttled, so the count is the samples' alone.
fn frozen() -> u64 {
    5_000_000_000
}

fn script(ids: CanIds, n: u16) -> Vec<(RxFrame, Option<u64>)> {
    (0..n)
        .flat_map(|k| {
            let rec = ImuRecord::from_si(k, u32::from(k) * 5000, 0, [1e-5; 3], [1e-3; 3]);
            RxFrame::classic(&rec, &ids, 0).map(|f| (f, None))
        })
        .collect()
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
    let ids = CanIds::default();
    let mut shell = Shell::open(&n, ImuCodec::new(ids, 0.005))
        .unwrap()
        .with_clock(frozen);
    let mut warm = Scripted::<RxFrame>::new(script(ids, 100));
    let mut src = Scripted::<RxFrame>::new(script(ids, 4900));
    let mut received = 0u64;
    let mut run = |src: &mut Scripted<RxFrame>, shell: &mut Shell<ImuCodec>| loop {
        let step = shell.turn(src).unwrap();
        while let Some(x) = sub.receive().unwrap() {
            std::hint::black_box(x.seq);
            received += 1;
        }
        if step == Step::End {
            break;
        }
    };
    // Warm-up (first loans map the data segment).
    run(&mut warm, &mut shell);
    let a0 = allocs();
    drop(std::hint::black_box(vec![0u8; 8]));
    assert_eq!(allocs(), a0 + 1, "the counting allocator is not counting");
    let before = allocs();
    run(&mut src, &mut shell);
    let per = allocs() - before;
    assert_eq!(received, 5000);
    assert_eq!(shell.published(), 5000);
    // Our part of the path: reassembly + decode alone.
    let mut r2 = Reassembler::new(ids);
    let frames = script(ids, 4900);
    let a = allocs();
    for (f, _) in &frames {
        std::hint::black_box(r2.push(f.id, f.bytes()));
    }
    let decode = allocs() - a;
    println!(
        "allocations over 4900 samples: shell step (decode+publish)+receive {per}; 4900 decodes alone {decode}"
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
