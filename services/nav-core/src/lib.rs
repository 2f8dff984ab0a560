//! # nav-core: the pure navigation mathematics of ldv-nav
//!
//! This crate does no I/O, no IPC and reads no clock. Processes are thin
//! shells around its push API ([`Ins::push_imu`], [`Ins::state`]); time only
//! enters through the sample timestamps the caller passes in.
//! Nothing in a hot path allocates: all matrices are fixed-size `SMatrix`.
//!
//! ## Frames (written once, used everywhere; see also `docs/conventions.md`)
//! - `i` inertial, `e` Earth-fixed (WGS-84 ECEF),
//! - `n` navigation frame, East-North-Up at the point being navigated,
//! - `b` IMU body frame, Right-Forward-Up,
//! - `m` LDV / vehicle frame, Right-Forward-Up (coincides with the car body).
//!
//! ## Names
//! - `c_nb` is the direction-cosine matrix that maps b-axes vectors to
//!   n axes: `v_n = c_nb * v_b`. `c_bn = c_nb.transpose()`. `q_nb` is the
//!   same rotation as a unit quaternion.
//! - `w_ib_b` is the angular rate of b relative to i, in b axes; `w_ie_n`,
//!   `w_en_n`, `w_in_n` likewise.
//! - `f_b` is specific force in b axes; `v_n` ground velocity in n axes.
//! - `l_bg_m` is the lever arm from O_g (carrier centre) to O_b (IMU centre)
//!   in m axes, `l_mg_m` from O_g to O_m (LDV measurement centre).
//!
//! ## Attitude
//! `c_nb = Rz(yaw) * Rx(pitch) * Ry(roll)` with active elementary rotations,
//! yaw about Up, counter-clockwise positive, 0 when the forward axis points
//! North (true heading = -yaw); pitch about the right axis, nose up positive;
//! roll about the forward axis, right side down positive (PSINS convention).
//!
//! ## Error states
//! Phi-angle (psi-free) form: the computed attitude is
//! `c_nb_computed = (I - [phi x]) c_nb_true`, `dv = v_computed - v_true`,
//! `dp = [dlat, dlon, dh]` (rad, rad, m), `eps` gyro bias (rad/s, b axes),
//! `nabla` accelerometer bias (m/s^2, b axes). The layout lives in [`idx`].
#![forbid(unsafe_code)]

mod aiding;
pub mod align;
pub mod calib;
pub mod dr;
pub mod earth;
pub mod error;
pub mod error_model;
pub mod gate_watch;
pub mod gemm;
pub mod history;
pub mod idx;
pub mod imu_scale;
pub mod ins;
pub mod kf;
pub mod lat_trig;
pub mod ldv_config;
pub mod ldv_filter;
pub mod ldv_meas;
mod ldv_pair;
mod ldv_screen;
pub mod ldv_time;
mod low_pass;
pub mod mech;
pub mod navigator;
pub mod navigator_types;
pub mod preset;
pub mod propagate;
pub mod rotation;
mod row_blocks;
pub mod row_noise;
pub mod row_whiten;
pub mod settings;
pub mod slip_prior;
pub mod small_rotation;
pub mod spec;
pub mod stationary;
pub mod types;

pub use error::NavError;
pub use ins::{Ins, InsConfig, InsState, Phase};
pub use types::{Geodetic, ImuIncrement, Mat3, NavState, Vec3};
