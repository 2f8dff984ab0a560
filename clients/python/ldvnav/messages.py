"""ctypes mirrors of the ldv-nav messages (docs/messages.md).

GENERATED from the Rust layout by shared-types/tests/python_mirror.rs; do not edit.
Regenerate: UPDATE_PYTHON=1 cargo test -p ldvnav-types --test python_mirror
"""

import ctypes

SCHEMA_VERSION = 1


class ImuSample(ctypes.Structure):
    """`ldvnav_types::ImuSample`, service `ldvnav/imu`."""

    _fields_ = [
        ("schema", ctypes.c_uint32),
        ("flags", ctypes.c_uint32),
        ("seq", ctypes.c_uint64),
        ("t_ns", ctypes.c_uint64),
        ("device_t_us", ctypes.c_uint64),
        ("device_counter", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
        ("dt_s", ctypes.c_double),
        ("d_theta_rad", ctypes.c_double * 3),
        ("d_v_mps", ctypes.c_double * 3),
    ]
    SERVICE = "ldvnav/imu"
    EVENT = "ldvnav/imu/event"
    RUST_SIZE = 96
    RUST_OFFSETS = {"schema": 0, "flags": 4, "seq": 8, "t_ns": 16, "device_t_us": 24, "device_counter": 32, "reserved": 36, "dt_s": 40, "d_theta_rad": 48, "d_v_mps": 72}

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name the Rust side registers."""
        return "ldvnav::ImuSample.v1"


class LdvSample(ctypes.Structure):
    """`ldvnav_types::LdvSample`, service `ldvnav/ldv`."""

    _fields_ = [
        ("schema", ctypes.c_uint32),
        ("flags", ctypes.c_uint32),
        ("seq", ctypes.c_uint64),
        ("t_ns", ctypes.c_uint64),
        ("device_t_us", ctypes.c_uint64),
        ("device_counter", ctypes.c_uint32),
        ("device_status", ctypes.c_uint32),
        ("speed_mps", ctypes.c_double),
    ]
    SERVICE = "ldvnav/ldv"
    EVENT = "ldvnav/ldv/event"
    RUST_SIZE = 48
    RUST_OFFSETS = {"schema": 0, "flags": 4, "seq": 8, "t_ns": 16, "device_t_us": 24, "device_counter": 32, "device_status": 36, "speed_mps": 40}

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name the Rust side registers."""
        return "ldvnav::LdvSample.v1"


class DriverStatus(ctypes.Structure):
    """`ldvnav_types::DriverStatus`, service `ldvnav/driver-status`."""

    _fields_ = [
        ("schema", ctypes.c_uint32),
        ("driver", ctypes.c_uint32),
        ("seq", ctypes.c_uint64),
        ("t_ns", ctypes.c_uint64),
        ("published", ctypes.c_uint64),
        ("received", ctypes.c_uint64),
        ("crc_errors", ctypes.c_uint64),
        ("malformed", ctypes.c_uint64),
        ("resyncs", ctypes.c_uint64),
        ("counter_gaps", ctypes.c_uint64),
        ("duplicates", ctypes.c_uint64),
        ("link_errors", ctypes.c_uint64),
        ("link_up", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
    ]
    SERVICE = "ldvnav/driver-status"
    EVENT = "ldvnav/driver-status/event"
    RUST_SIZE = 96
    RUST_OFFSETS = {"schema": 0, "driver": 4, "seq": 8, "t_ns": 16, "published": 24, "received": 32, "crc_errors": 40, "malformed": 48, "resyncs": 56, "counter_gaps": 64, "duplicates": 72, "link_errors": 80, "link_up": 88, "reserved": 92}

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name the Rust side registers."""
        return "ldvnav::DriverStatus.v1"


class VelocityMsg(ctypes.Structure):
    """`ldvnav_types::VelocityMsg`, service `ldvnav/velocity`."""

    _fields_ = [
        ("schema", ctypes.c_uint32),
        ("flags", ctypes.c_uint32),
        ("seq", ctypes.c_uint64),
        ("t_ns", ctypes.c_uint64),
        ("t_nav_us", ctypes.c_uint64),
        ("source_seq", ctypes.c_uint64),
        ("source_t_ns", ctypes.c_uint64),
        ("reading_mps", ctypes.c_double),
        ("speed_g_mps", ctypes.c_double),
        ("sigma_speed_mps", ctypes.c_double),
        ("v_b_m_mps", ctypes.c_double * 3),
        ("v_b_n_mps", ctypes.c_double * 3),
        ("sigma_v_n_mps", ctypes.c_double * 3),
    ]
    SERVICE = "ldvnav/velocity"
    EVENT = "ldvnav/velocity/event"
    RUST_SIZE = 144
    RUST_OFFSETS = {"schema": 0, "flags": 4, "seq": 8, "t_ns": 16, "t_nav_us": 24, "source_seq": 32, "source_t_ns": 40, "reading_mps": 48, "speed_g_mps": 56, "sigma_speed_mps": 64, "v_b_m_mps": 72, "v_b_n_mps": 96, "sigma_v_n_mps": 120}

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name the Rust side registers."""
        return "ldvnav::VelocityMsg.v1"


class NavStateMsg(ctypes.Structure):
    """`ldvnav_types::NavStateMsg`, service `ldvnav/nav`."""

    _fields_ = [
        ("schema", ctypes.c_uint32),
        ("flags", ctypes.c_uint32),
        ("seq", ctypes.c_uint64),
        ("t_ns", ctypes.c_uint64),
        ("t_nav_us", ctypes.c_uint64),
        ("source_seq", ctypes.c_uint64),
        ("source_t_ns", ctypes.c_uint64),
        ("phase", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
        ("lat_rad", ctypes.c_double),
        ("lon_rad", ctypes.c_double),
        ("h_m", ctypes.c_double),
        ("v_n_mps", ctypes.c_double * 3),
        ("euler_rad", ctypes.c_double * 3),
        ("sigma_pos_m", ctypes.c_double * 3),
        ("sigma_v_mps", ctypes.c_double * 3),
        ("sigma_att_rad", ctypes.c_double * 3),
        ("bias_g_radps", ctypes.c_double * 3),
        ("bias_a_mps2", ctypes.c_double * 3),
    ]
    SERVICE = "ldvnav/nav"
    EVENT = "ldvnav/nav/event"
    RUST_SIZE = 248
    RUST_OFFSETS = {"schema": 0, "flags": 4, "seq": 8, "t_ns": 16, "t_nav_us": 24, "source_seq": 32, "source_t_ns": 40, "phase": 48, "reserved": 52, "lat_rad": 56, "lon_rad": 64, "h_m": 72, "v_n_mps": 80, "euler_rad": 104, "sigma_pos_m": 128, "sigma_v_mps": 152, "sigma_att_rad": 176, "bias_g_radps": 200, "bias_a_mps2": 224}

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name the Rust side registers."""
        return "ldvnav::NavStateMsg.v1"


class CalibrationMsg(ctypes.Structure):
    """`ldvnav_types::CalibrationMsg`, service `ldvnav/calibration`."""

    _fields_ = [
        ("schema", ctypes.c_uint32),
        ("flags", ctypes.c_uint32),
        ("seq", ctypes.c_uint64),
        ("t_ns", ctypes.c_uint64),
        ("t_nav_us", ctypes.c_uint64),
        ("values", ctypes.c_double * 8),
        ("sigma", ctypes.c_double * 8),
        ("converged_mask", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
        ("slip_rad_per_mps2", ctypes.c_double),
        ("pitch_c_rad_per_mps2", ctypes.c_double),
        ("updates", ctypes.c_uint64),
        ("rejected", ctypes.c_uint64),
        ("zupts", ctypes.c_uint64),
        ("saved_generation", ctypes.c_uint64),
    ]
    SERVICE = "ldvnav/calibration"
    EVENT = "ldvnav/calibration/event"
    RUST_SIZE = 216
    RUST_OFFSETS = {"schema": 0, "flags": 4, "seq": 8, "t_ns": 16, "t_nav_us": 24, "values": 32, "sigma": 96, "converged_mask": 160, "reserved": 164, "slip_rad_per_mps2": 168, "pitch_c_rad_per_mps2": 176, "updates": 184, "rejected": 192, "zupts": 200, "saved_generation": 208}

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name the Rust side registers."""
        return "ldvnav::CalibrationMsg.v1"


class FusionStatus(ctypes.Structure):
    """`ldvnav_types::FusionStatus`, service `ldvnav/status`."""

    _fields_ = [
        ("schema", ctypes.c_uint32),
        ("alarms", ctypes.c_uint32),
        ("seq", ctypes.c_uint64),
        ("t_ns", ctypes.c_uint64),
        ("phase", ctypes.c_uint32),
        ("reserved", ctypes.c_uint32),
        ("imu_rate_hz", ctypes.c_double),
        ("ldv_rate_hz", ctypes.c_double),
        ("imu_received", ctypes.c_uint64),
        ("ldv_received", ctypes.c_uint64),
        ("imu_lost", ctypes.c_uint64),
        ("ldv_lost", ctypes.c_uint64),
        ("duplicates", ctypes.c_uint64),
        ("late", ctypes.c_uint64),
        ("invalid", ctypes.c_uint64),
        ("imu_gaps_bridged", ctypes.c_uint64),
        ("updates", ctypes.c_uint64),
        ("gated", ctypes.c_uint64),
        ("last_nis", ctypes.c_double),
        ("mean_nis", ctypes.c_double),
        ("publisher_restarts", ctypes.c_uint64),
    ]
    SERVICE = "ldvnav/status"
    EVENT = "ldvnav/status/event"
    RUST_SIZE = 152
    RUST_OFFSETS = {"schema": 0, "alarms": 4, "seq": 8, "t_ns": 16, "phase": 24, "reserved": 28, "imu_rate_hz": 32, "ldv_rate_hz": 40, "imu_received": 48, "ldv_received": 56, "imu_lost": 64, "ldv_lost": 72, "duplicates": 80, "late": 88, "invalid": 96, "imu_gaps_bridged": 104, "updates": 112, "gated": 120, "last_nis": 128, "mean_nis": 136, "publisher_restarts": 144}

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name the Rust side registers."""
        return "ldvnav::FusionStatus.v1"


class DrMsg(ctypes.Structure):
    """`ldvnav_types::DrMsg`, service `ldvnav/dr`."""

    _fields_ = [
        ("schema", ctypes.c_uint32),
        ("flags", ctypes.c_uint32),
        ("seq", ctypes.c_uint64),
        ("t_ns", ctypes.c_uint64),
        ("t_nav_us", ctypes.c_uint64),
        ("lat_rad", ctypes.c_double),
        ("lon_rad", ctypes.c_double),
        ("h_m", ctypes.c_double),
        ("v_n_mps", ctypes.c_double * 3),
        ("euler_rad", ctypes.c_double * 3),
        ("distance_m", ctypes.c_double),
        ("calibration_updates", ctypes.c_uint64),
    ]
    SERVICE = "ldvnav/dr"
    EVENT = "ldvnav/dr/event"
    RUST_SIZE = 120
    RUST_OFFSETS = {"schema": 0, "flags": 4, "seq": 8, "t_ns": 16, "t_nav_us": 24, "lat_rad": 32, "lon_rad": 40, "h_m": 48, "v_n_mps": 56, "euler_rad": 80, "distance_m": 104, "calibration_updates": 112}

    @staticmethod
    def type_name() -> str:
        """The iceoryx2 type name the Rust side registers."""
        return "ldvnav::DrMsg.v1"


MESSAGES = [ImuSample, LdvSample, DriverStatus, VelocityMsg, NavStateMsg, CalibrationMsg, FusionStatus, DrMsg]
