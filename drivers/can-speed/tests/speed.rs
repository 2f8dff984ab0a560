//! The car's speed from its DBC (`tests/dbc/car.dbc`, Motorola signals
//! with an offset, a multiplexed extended-id message and other traffic):
//! the rear wheels' mean to the DBC's resolution, readings flagged as a
//! wheel odometer on the frame's clock, the counter's gaps, other messages
//! ignored, and a mapping that does not fit the DBC naming its field.
use can_speed::{SpeedCodec, SpeedMapping};
use driver_common::{Codec, Rx};
use imu_can::candump::RxFrame;
use ldvnav_types::{ldv_flags, LdvSample};
use std::path::Path;

fn data(name: &str) -> std::path::PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("tests/dbc")
        .join(name)
}

fn map_of(text: &str) -> Result<SpeedCodec, driver_common::DriverError> {
    let dir = tempfile::tempdir().unwrap();
    std::fs::copy(data("car.dbc"), dir.path().join("car.dbc")).unwrap();
    let p = dir.path().join("m.toml");
    std::fs::write(&p, text).unwrap();
    SpeedCodec::open(&p)
}

fn run(codec: &mut SpeedCodec, frames: &[RxFrame]) -> Vec<LdvSample> {
    let mut out = Vec::new();
    for f in frames {
        codec
            .push(f, Rx::at(f.t_us * 1000), &mut |s| {
                out.push(s);
                Ok(())
            })
            .unwrap();
    }
    out
}

#[test]
fn the_rear_wheels_mean_is_the_speed_to_the_dbc_resolution() {
    let mut codec = SpeedCodec::open(&data("car_speed.toml")).unwrap();
    let mut frames = Vec::new();
    let speeds = [(0.0, 0.0), (10.0, 10.4), (25.123, 24.9), (3.0, 2.0)];
    for (k, (rl, rr)) in speeds.iter().enumerate() {
        let (id, bytes) = codec.encode(&[*rl, *rr], k as u64, 8);
        let t = 1_000_000 + 20_000 * k as u64;
        frames.push(RxFrame::data(t, 0x123, &[1, 2, 3])); // another node's frame
        frames.push(RxFrame::data(t + 10, id, &bytes));
    }
    let got = run(&mut codec, &frames);
    assert_eq!(got.len(), speeds.len());
    assert_eq!(codec.foreign(), speeds.len() as u64);
    let lsb = 0.01 / 3.6;
    for (s, (rl, rr)) in got.iter().zip(speeds) {
        let want = 0.5 * (rl + rr);
        assert!(
            (s.speed_mps - want).abs() <= 0.5 * lsb + 1e-12,
            "{} vs {want}",
            s.speed_mps
        );
        assert_eq!(s.flags, ldv_flags::VALID | ldv_flags::WHEEL_ODOMETER);
    }
    assert_eq!(got[1].device_t_us, 1_020_010, "the frame's own time");
    assert_eq!(
        got[0].speed_mps, 0.0,
        "at rest exactly zero (the offset is a whole LSB count)"
    );
}

#[test]
fn a_vehicle_speed_signal_with_a_counter_counts_its_gaps() {
    let text = "dbc = \"car.dbc\"\ncomplete_on = \"VEHICLE_SPEED\"\nunit = \"km/h\"\n\
        signals = [{ message = \"VEHICLE_SPEED\", signal = \"VEH_SPEED\" }]\n\
        counter = { message = \"VEHICLE_SPEED\", signal = \"SPEED_COUNTER\" }\n";
    let mut codec = map_of(text).unwrap();
    let frames: Vec<RxFrame> = [0u64, 1, 2, 5, 5, 6]
        .iter()
        .enumerate()
        .map(|(k, c)| {
            let (id, b) = codec.encode(&[20.0], *c, 8);
            RxFrame::data(1000 * k as u64, id, &b)
        })
        .collect();
    let got = run(&mut codec, &frames);
    let c = codec.counts();
    assert_eq!((got.len(), c.counter_gaps, c.duplicates), (5, 2, 1));
    assert!(got[3].flags & ldv_flags::AFTER_GAP != 0);
    assert!((got[0].speed_mps - 20.0).abs() <= 0.5 * 0.01 / 3.6 + 1e-12);
    // A 4-bit counter wraps: 15 -> 0 is no gap.
    let mut codec = map_of(text).unwrap();
    let f: Vec<RxFrame> = [14u64, 15, 16]
        .iter()
        .map(|c| {
            let (id, b) = codec.encode(&[1.0], *c, 8);
            RxFrame::data(*c, id, &b)
        })
        .collect();
    run(&mut codec, &f);
    assert_eq!(codec.counts().counter_gaps, 0);
}

#[test]
fn a_mapping_that_does_not_fit_the_car_dbc_names_its_field() {
    let base = std::fs::read_to_string(data("car_speed.toml")).unwrap();
    for (from, to, field) in [
        (
            "signal = \"WHEEL_SPEED_RL\"",
            "signal = \"WHEEL_SPEED_RX\"",
            "signals",
        ),
        (
            "complete_on = \"WHEEL_SPEEDS\"",
            "complete_on = \"STEER_ANGLE\"",
            "complete_on",
        ),
        ("unit = \"km/h\"", "unit = \"kph\"", "unit"),
        ("dbc = \"car.dbc\"", "dbc = \"missing.dbc\"", "dbc"),
    ] {
        assert!(base.contains(from), "{from}");
        let e = map_of(&base.replacen(from, to, 1))
            .err()
            .expect("accepted")
            .to_string();
        assert!(e.contains(field), "{e}");
        println!("{e}");
    }
    let m: SpeedMapping = Default::default();
    assert!(driver_common::Checked::check(&m).is_err());
}
