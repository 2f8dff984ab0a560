//! Cost per IMU sample on the driver's hot path: reassembly + decode of five
//! classic frames; and that plus the zero-copy iceoryx2 publish with event
//! notification to one connected subscriber that receives it.
use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use imu_can::proto::ImuRecord;
use imu_can::{CanIds, Reassembler};
use ldvnav_ipc::{node, subscriber, EventPublisher, IpcSettings};
use ldvnav_types::{ImuSample, SCHEMA_VERSION};

fn bench(c: &mut Criterion) {
    let ids = CanIds::default();
    let n = 10_000usize;
    let frames: Vec<[[u8; 8]; 5]> = (0..n as u16)
        .map(|k| ImuRecord::from_si(k, u32::from(k) * 5000, 0, [1e-5; 3], [1e-3; 3]).to_classic())
        .collect();
    let mut g = c.benchmark_group("imu_sample");
    g.throughput(Throughput::Elements(n as u64));
    g.bench_function("decode", |b| {
        b.iter(|| {
            let mut r = Reassembler::new(ids);
            for f in &frames {
                for (i, x) in f.iter().enumerate() {
                    black_box(r.push(ids.classic_base + i as u32, x));
                }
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
    let mut publ = EventPublisher::<ImuSample>::open(&nd).unwrap();
    g.bench_function("decode+publish+receive", |b| {
        b.iter(|| {
            let mut r = Reassembler::new(ids);
            for f in &frames {
                for (i, x) in f.iter().enumerate() {
                    if let Some(d) = r.push(ids.classic_base + i as u32, x) {
                        publ.publish(|seq| ImuSample {
                            schema: SCHEMA_VERSION,
                            flags: 1,
                            seq,
                            t_ns: 0,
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
                    black_box(x.seq);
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
