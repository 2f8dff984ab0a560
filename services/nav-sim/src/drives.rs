//! Preset drives.
use crate::profile::{Profile, ProfileBuilder};

/// The paper-like 40-minute drive: 15 min static, then 25 min of turns both
/// ways, three U-turns, S-bends and hills of 2-5 deg, ~17 km, ending at rest.
pub fn paper_drive(yaw0_deg: f64) -> Profile {
    paper_moves(ProfileBuilder::new(yaw0_deg.to_radians()).stand(900.0)).build()
}

/// A one-hour drive (the performance benchmark's): 5 min static, the paper
/// drive's 25 minutes of manoeuvres twice, then standing to the hour.
pub fn hour_drive(yaw0_deg: f64) -> Profile {
    let b = paper_moves(paper_moves(
        ProfileBuilder::new(yaw0_deg.to_radians()).stand(300.0),
    ));
    let rest = 3600.0 - b.duration_s();
    b.stand(rest.max(1.0)).build()
}

/// The manoeuvres of [`paper_drive`] after its static start, ending at rest.
fn paper_moves(b: ProfileBuilder) -> ProfileBuilder {
    b.accelerate(20.0, 12.0)
        .cruise(60.0)
        .turn(15.0, 90.0)
        .cruise(40.0)
        .hill(40.0, 3.0)
        .turn(15.0, -90.0)
        .cruise(45.0)
        .accelerate(10.0, -7.0)
        .turn(25.0, 180.0)
        .accelerate(15.0, 13.0)
        .cruise(60.0)
        .hill(50.0, -4.0)
        .turn(20.0, -60.0)
        .cruise(40.0)
        .turn(12.0, 45.0)
        .cruise(30.0)
        .accelerate(15.0, -10.0)
        .turn(18.0, -90.0)
        .hill(30.0, 5.0)
        .accelerate(10.0, 4.0)
        .turn(15.0, 90.0)
        .cruise(50.0)
        .accelerate(15.0, -8.0)
        .turn(30.0, -180.0)
        .accelerate(20.0, 16.0)
        .cruise(80.0)
        .turn(25.0, 30.0)
        .hill(60.0, 2.0)
        .turn(25.0, -30.0)
        .cruise(60.0)
        .accelerate(20.0, -12.0)
        .turn(15.0, 90.0)
        .turn(15.0, -90.0)
        .accelerate(15.0, 6.0)
        .hill(40.0, -3.0)
        .turn(20.0, -120.0)
        .cruise(60.0)
        .turn(20.0, 150.0)
        .cruise(50.0)
        .accelerate(10.0, -8.0)
        .turn(20.0, 180.0)
        .accelerate(20.0, 10.0)
        .cruise(70.0)
        .hill(40.0, 4.0)
        .turn(20.0, -90.0)
        .cruise(60.0)
        .accelerate(30.0, -16.0)
        .stand(25.0)
}

/// A shorter drive for quick tests: `static_s` static, then two turns, a
/// U-turn and a hill (about 5 minutes of motion).
pub fn short_drive(static_s: f64, yaw0_deg: f64) -> Profile {
    short_moves(ProfileBuilder::new(yaw0_deg.to_radians()).stand(static_s))
        .stand(5.0)
        .build()
}

/// A drive with stops for restarts (the systemd tier): `static_s` static,
/// then `laps` times the manoeuvres of [`short_drive`], each followed by a
/// stop of `stop_s` (long enough for a restarted fusiond to align again).
pub fn stops_drive(static_s: f64, stop_s: f64, laps: usize, yaw0_deg: f64) -> Profile {
    let mut b = ProfileBuilder::new(yaw0_deg.to_radians()).stand(static_s);
    for _ in 0..laps {
        b = short_moves(b).stand(stop_s);
    }
    b.build()
}

/// The manoeuvres of [`short_drive`], from rest to rest.
fn short_moves(b: ProfileBuilder) -> ProfileBuilder {
    b.accelerate(15.0, 10.0)
        .cruise(20.0)
        .turn(12.0, 90.0)
        .hill(30.0, 3.0)
        .turn(12.0, -90.0)
        .accelerate(10.0, -5.0)
        .turn(20.0, 180.0)
        .accelerate(10.0, 7.0)
        .turn(15.0, -45.0)
        .cruise(20.0)
        .turn(15.0, 45.0)
        .accelerate(15.0, -12.0)
}

/// Control drive: static start, then straight at constant speed (no
/// rotation at all after the start-up), for the observability check.
pub fn straight_drive(static_s: f64, cruise_s: f64, yaw0_deg: f64) -> Profile {
    ProfileBuilder::new(yaw0_deg.to_radians())
        .stand(static_s)
        .accelerate(20.0, 15.0)
        .cruise(cruise_s)
        .build()
}

/// A town drive drawn per seed: `static_s` at rest, then about
/// `moving_s` of stop-and-go town driving (speeds 4-16 m/s, accelerations
/// 0.8-2.5 m/s^2, turns of 30-120 deg both ways at 1.5-3.5 m/s^2 of lateral
/// acceleration, U-turns at walking pace, hills of 1-5 deg, stops of 5-30 s),
/// ending at rest. `roll_per_lat_accel` is the road frame's roll in turns (the
/// ideal car rolls about O_g with it; a realistic car gets 0 and rolls by its
/// own suspension, [`crate::car`]).
pub fn town_drive(seed: u64, static_s: f64, moving_s: f64, roll_per_lat_accel: f64) -> Profile {
    use rand::{Rng, SeedableRng};
    let mut r = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x544f_574e);
    let mut u = |lo: f64, hi: f64| lo + (hi - lo) * r.gen::<f64>();
    // Durations on a 0.1 s grid keep segment ends on the IMU grid.
    let q = |t: f64| (t.max(0.1) * 10.0).round() / 10.0;
    let mut b = ProfileBuilder::new(u(-180.0, 180.0).to_radians());
    b.roll_per_lat_accel = roll_per_lat_accel;
    let mut b = b.stand(static_s);
    let end = static_s + moving_s;
    while b.duration_s() < end - 60.0 {
        let v = b.speed();
        let pick = u(0.0, 1.0);
        b = if v < 1.0 {
            let target = u(6.0, 16.0);
            b.accelerate(q(target / u(0.8, 2.5)), target)
        } else if pick < 0.30 {
            let dpsi = u(30.0, 120.0) * if u(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 };
            let t = 8.0 / 3.0 * v * dpsi.abs().to_radians() / u(1.5, 3.5);
            b.turn(q(t.max(4.0)), dpsi)
        } else if pick < 0.45 {
            b.cruise(q(u(5.0, 40.0)))
        } else if pick < 0.60 {
            let target = u(4.0, 16.0);
            let dv = target - v;
            b.accelerate(q(dv.abs() / u(0.8, 2.5)), dv)
        } else if pick < 0.70 {
            b.hill(
                q(u(20.0, 60.0)),
                u(1.0, 5.0) * if u(0.0, 1.0) < 0.5 { -1.0 } else { 1.0 },
            )
        } else if pick < 0.80 {
            // U-turn at walking pace, then away again.
            let slow = u(2.5, 5.0);
            let b = if v > slow {
                b.accelerate(q((v - slow) / u(1.0, 2.5)), slow - v)
            } else {
                b
            };
            let dpsi = if u(0.0, 1.0) < 0.5 { 180.0 } else { -180.0 };
            b.turn(q(u(10.0, 20.0)), dpsi)
        } else if pick < 0.90 {
            // A stop.
            b.accelerate(q(v / u(1.0, 3.0)), -v).stand(q(u(5.0, 30.0)))
        } else {
            // A slalom-like S-bend at moderate lateral acceleration.
            let d = u(15.0, 40.0);
            let t = (8.0 / 3.0 * v * d.to_radians() / u(1.0, 3.0)).max(3.0);
            b.turn(q(t), d).turn(q(t), -2.0 * d).turn(q(t), d)
        };
    }
    let v = b.speed();
    let b = if v > 0.0 {
        b.accelerate(q(v / 1.5), -v)
    } else {
        b
    };
    b.stand(20.0).build()
}
