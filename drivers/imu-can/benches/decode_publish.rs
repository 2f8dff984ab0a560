//! Cost per IMU sample on the driver's hot path: reassembly + decode of five
//! classic frames; and the real shell's loop body around it (`Shell::turn`
//! per frame: the IMU codec, zero-copy iceoryx2 publish with event
//! notification to one connected subscriber that receives it, the status
//! check).
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use driver_common::{Scripted, Shell, Step};
use imu_can::candump::RxFrame;
use imu_can::proto::ImuRecord;
use imu_can::{CanIds, ImuCodec, Reassembler};
use ldvnav_ipc::{node, subscriber, IpcSettings};
use ldvnav_types::ImuSample;

fn bench(c: &mut Criterion) {
    let ids = CanIds::default();
    let n = 10_000usize;
    let frames: Vec<(RxFrame, Option<u64>)> = (0..n as u16)
        .flat_map(|k| {
            let rec = ImuRecord::from_si(k, u32::from(k) * 5000, 0, [1e-5; 3], [1e-3; 3]);
            RxFrame::classic(&rec, &ids, 0).map(|f| (f, None))
        })
        .collect();
    let mut g = c.benchmark_group("imu_sample");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("decode", |b| {
        b.iter(|| {
            let mut r = Reassembler::new(ids);
            for (f, _) in &frames {
                black_box(r.push(f.id, f.bytes()));
            }
            r.stats.decoded
        })
    });
    let s = IpcSettings {
        node_name: "bench".into(),
        prefix: "ldvb_imu_".into(),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    };
    let nd = node(&s).unwrap();
    let sub = subscriber::<ImuSample>(&nd, ldvnav_types::service::IMU).unwrap();
    let mut shell = Shell::open(&nd, ImuCodec::new(ids, 0.005)).unwrap();
    let mut src = Scripted::<RxFrame>::new(frames);
    g.bench_function("shell turn (decode+publish)+receive", |b| {
        b.iter(|| {
            src.rewind();
            let mut seen = shell.published();
            loop {
                let step = shell.turn(&mut src).unwrap();
                // The subscriber takes each sample as it is published.
                if shell.published() != seen {
                    seen = shell.published();
                    while let Some(x) = sub.receive().unwrap() {
                        black_box(x.seq);
                    }
                }
                if step == Step::End {
                    break;
                }
            }
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().sample_size(10);
    targets = bench
}
criterion_main!(benches);
