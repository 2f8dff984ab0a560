//! Turning the navigator's state into the published messages (field
//! meanings: docs/messages.md). Sequence numbers and publication times are
//! filled in by the publisher; everything here is pure.
use ldvnav_types::{
    calibration_flags, nav_flags, phase, velocity_flags, CalibrationMsg, NavStateMsg, VelocityMsg,
    SCHEMA_VERSION,
};
use nav_core::calib::LdvModelKind;
use nav_core::earth;
use nav_core::idx;
use nav_core::ldv_filter::{LdvCounters, LdvOutcome, PMat};
use nav_core::ldv_meas::MeasOptions;
use nav_core::navigator::NavigatorState;
use nav_core::Phase;

/// The message's phase code.
pub fn phase_code(p: Option<Phase>) -> u32 {
    match p {
        None => phase::WAITING,
        Some(Phase::Coarse) => phase::COARSE,
        Some(Phase::Fine) => phase::FINE,
        Some(Phase::Navigating) => phase::NAVIGATING,
    }
}

fn v3(v: &nav_core::Vec3) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

fn sig(p: &PMat, i: usize) -> f64 {
    p[(i, i)].max(0.0).sqrt()
}

/// The navigation-state message of one epoch.
pub fn nav_msg(st: &NavigatorState, p: Option<&PMat>, flags: u32, t_nav_us: u64) -> NavStateMsg {
    let n = &st.nav;
    let mut m = NavStateMsg {
        schema: SCHEMA_VERSION,
        flags,
        t_nav_us,
        phase: phase_code(Some(st.phase)),
        lat_rad: n.pos.lat_rad,
        lon_rad: n.pos.lon_rad,
        h_m: n.pos.h_m,
        v_n_mps: v3(&n.v_n),
        euler_rad: [st.euler.roll, st.euler.pitch, st.euler.yaw],
        bias_g_radps: v3(&st.bias_g_b),
        bias_a_mps2: v3(&st.bias_a_b),
        sigma_pos_m: [f64::NAN; 3],
        sigma_v_mps: [f64::NAN; 3],
        sigma_att_rad: [f64::NAN; 3],
        ..Default::default()
    };
    if let Some(p) = p {
        let r = earth::radii(n.pos.lat_rad);
        let (lat, lon, h) = (
            idx::at(idx::POS),
            idx::at(idx::POS) + 1,
            idx::at(idx::POS) + 2,
        );
        m.sigma_pos_m = [
            sig(p, lon) * (r.rn + n.pos.h_m) * n.pos.lat_rad.cos(),
            sig(p, lat) * (r.rm + n.pos.h_m),
            sig(p, h),
        ];
        let v = idx::at(idx::VEL);
        m.sigma_v_mps = [sig(p, v), sig(p, v + 1), sig(p, v + 2)];
        let a = idx::at(idx::PHI);
        m.sigma_att_rad = [sig(p, a), sig(p, a + 1), sig(p, a + 2)];
    }
    if st.phase == Phase::Navigating {
        m.flags |= nav_flags::ALIGNED;
    }
    m
}

/// The compensated-velocity message of one LDV reading.
pub fn velocity_msg(
    st: &NavigatorState,
    p: &PMat,
    outcome: LdvOutcome,
    reading_mps: f64,
    t_nav_us: u64,
) -> VelocityMsg {
    let c = &st.velocity;
    let mut flags = velocity_flags::VALID;
    flags |= match outcome {
        LdvOutcome::Updated { .. } => velocity_flags::UPDATED,
        LdvOutcome::Gated { .. } => velocity_flags::GATED,
        LdvOutcome::Zupt => velocity_flags::ZUPT | velocity_flags::LOW_SPEED,
        LdvOutcome::Slow => velocity_flags::LOW_SPEED,
        LdvOutcome::Held => velocity_flags::HELD,
        LdvOutcome::Queued | LdvOutcome::Aligning | LdvOutcome::Late => 0,
    };
    if all_converged(st) {
        flags |= velocity_flags::CALIBRATED;
    }
    let v = idx::at(idx::VEL);
    VelocityMsg {
        schema: SCHEMA_VERSION,
        flags,
        t_nav_us,
        reading_mps,
        speed_g_mps: c.speed_g_mps,
        sigma_speed_mps: c.sigma_speed_mps,
        v_b_m_mps: v3(&c.v_b_m),
        v_b_n_mps: v3(&c.v_b_n),
        sigma_v_n_mps: [sig(p, v), sig(p, v + 1), sig(p, v + 2)],
        ..Default::default()
    }
}

/// Converged bits, parameter order of the message.
pub fn converged_mask(st: &NavigatorState) -> u32 {
    st.converged
        .iter()
        .enumerate()
        .fold(0, |m, (i, &c)| m | (u32::from(c) << i))
}

/// Whether every parameter the drive makes observable has converged: the
/// scale factor, both misalignments and the lateral lever arm l_bg_y (the
/// others need manoeuvres a normal drive rarely has; docs/ldv-filter.md).
pub fn all_converged(st: &NavigatorState) -> bool {
    [0, 1, 2, 4].iter().all(|&i| st.converged[i])
}

/// The calibration message.
pub fn calibration_msg(
    st: &NavigatorState,
    counters: &LdvCounters,
    meas: &MeasOptions,
    from_file: bool,
    saved_generation: u64,
    save_failed: bool,
    t_nav_us: u64,
) -> CalibrationMsg {
    let mut flags = 0;
    if from_file {
        flags |= calibration_flags::FROM_FILE;
    }
    if all_converged(st) {
        flags |= calibration_flags::CONVERGED;
    }
    if save_failed {
        flags |= calibration_flags::SAVE_FAILED;
    }
    // The measurement model, so that a consumer (deadreckond) compensates
    // readings the way the filter does.
    for (on, bit) in [
        (
            meas.model == LdvModelKind::CarrierCentre,
            calibration_flags::CARRIER_CENTRE,
        ),
        (!meas.exact_rotation, calibration_flags::SMALL_ANGLE),
        (meas.slip_state, calibration_flags::SLIP_STATE),
        (meas.pitch_state, calibration_flags::PITCH_STATE),
        (meas.car_states, calibration_flags::CAR_STATES),
    ] {
        if on {
            flags |= bit;
        }
    }
    CalibrationMsg {
        schema: SCHEMA_VERSION,
        flags,
        t_nav_us,
        values: st.cal.as_array(),
        sigma: st.cal_sigma,
        converged_mask: converged_mask(st),
        slip_rad_per_mps2: st.cal.slip_total(),
        pitch_c_rad_per_mps2: st.cal.pitch_c,
        updates: counters.updates,
        rejected: counters.rejected,
        zupts: counters.zupts,
        saved_generation,
        ..Default::default()
    }
}
