//! Record -> replay for `tests/pipeline.rs`: fusiond's outputs as logged, and
//! the same log's inputs through a new engine, as exact texts to compare.
use fusiond::engine::Out;
use ldvnav_log::Record;
use ldvnav_types::{CalibrationMsg, NavStateMsg, VelocityMsg};

/// fusiond's logged outputs, each as its exact text (Debug prints every
/// float so that it reads back to the same bits) without the publisher's
/// sequence number and clock.
pub type Outputs = (Vec<String>, Vec<String>, Vec<String>);

pub fn published(records: &[Record]) -> Outputs {
    let mut o = Outputs::default();
    for r in records {
        match r {
            Record::Nav(m) => o.0.push(format!(
                "{:?}",
                NavStateMsg {
                    seq: 0,
                    t_ns: 0,
                    ..*m
                }
            )),
            Record::Velocity(m) => o.1.push(format!(
                "{:?}",
                VelocityMsg {
                    seq: 0,
                    t_ns: 0,
                    ..*m
                }
            )),
            Record::Calibration(m) => o.2.push(cal_text(m)),
            _ => {}
        }
    }
    o
}

/// A calibration message without the publisher's fields and without the
/// generation of the last save: the shell's file writes, on its wall-clock
/// save period, not the engine's computation.
fn cal_text(m: &CalibrationMsg) -> String {
    format!(
        "{:?}",
        CalibrationMsg {
            seq: 0,
            t_ns: 0,
            saved_generation: 0,
            ..*m
        }
    )
}

/// The logged IMU and LDV samples through a new engine, in the order
/// fusiond drains them (reception stamps, IMU first on a tie), each at its
/// reception time, with the engine's clock tick after each.
pub fn replay(records: &[Record], cfg: &fusiond::config::FusionConfig) -> Outputs {
    let mut inputs: Vec<(u64, u8, &Record)> = records
        .iter()
        .filter_map(|r| match r {
            Record::Imu(s) => Some((s.t_ns, 0, r)),
            Record::Ldv(s) => Some((s.t_ns, 1, r)),
            _ => None,
        })
        .collect();
    inputs.sort_by_key(|x| (x.0, x.1));
    let mut f = fusiond::engine::Fusion::new(cfg, None).unwrap();
    let mut o = Outputs::default();
    for (now, _, r) in inputs {
        match r {
            Record::Imu(s) => f.push_imu(s, now),
            Record::Ldv(s) => f.push_ldv(s, now),
            _ => unreachable!(),
        }
        f.tick(now);
        while let Some(out) = f.pop_output() {
            match out {
                Out::Nav(m) => o.0.push(format!(
                    "{:?}",
                    NavStateMsg {
                        seq: 0,
                        t_ns: 0,
                        ..m
                    }
                )),
                Out::Velocity(m) => o.1.push(format!(
                    "{:?}",
                    VelocityMsg {
                        seq: 0,
                        t_ns: 0,
                        ..m
                    }
                )),
                Out::Calibration(m) => o.2.push(cal_text(&m)),
            }
        }
    }
    o
}
