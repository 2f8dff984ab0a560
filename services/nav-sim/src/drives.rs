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
    ProfileBuilder::new(yaw0_deg.to_radians())
        .stand(static_s)
        .accelerate(15.0, 10.0)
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
        .stand(5.0)
        .build()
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
