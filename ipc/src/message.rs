//! Each message type paired once with its services: its sequence number
//! ([`Sequenced`]) and its data and wake-up event services ([`Message`]),
//! so that `EventPublisher::<NavStateMsg>::open(&node)` and
//! `EventSubscriber::<NavStateMsg>::open(&node)` find them by themselves.
use crate::{EventPublisher, EventSubscriber, IpcError};
use iceoryx2::prelude::*;
use ldvnav_types::{
    service, CalibrationMsg, DrMsg, DriverStatus, FusionStatus, ImuSample, LdvSample, NavStateMsg,
    VelocityMsg,
};

/// A message that carries its publisher's sequence number.
pub trait Sequenced {
    /// The sequence number.
    fn seq(&self) -> u64;
    /// Put the publisher's sequence number in (a shell that publishes what
    /// a codec built).
    fn set_seq(&mut self, seq: u64);
}

/// A message type with its services (docs/messages.md).
pub trait Message: Copy + std::fmt::Debug + ZeroCopySend + Sequenced + 'static {
    /// Its service name.
    const SERVICE: &'static str;
    /// Its wake-up event service.
    const EVENT: &'static str;
}

macro_rules! message {
    ($($t:ty => $s:expr, $e:expr);* $(;)?) => {$(
        impl Sequenced for $t {
            fn seq(&self) -> u64 {
                self.seq
            }
            fn set_seq(&mut self, seq: u64) {
                self.seq = seq;
            }
        }
        impl Message for $t {
            const SERVICE: &'static str = $s;
            const EVENT: &'static str = $e;
        }
    )*};
}
message!(
    ImuSample => service::IMU, service::IMU_EVENT;
    LdvSample => service::LDV, service::LDV_EVENT;
    DriverStatus => service::DRIVER_STATUS, service::DRIVER_STATUS_EVENT;
    VelocityMsg => service::VELOCITY, service::VELOCITY_EVENT;
    NavStateMsg => service::NAV, service::NAV_EVENT;
    CalibrationMsg => service::CALIBRATION, service::CALIBRATION_EVENT;
    FusionStatus => service::STATUS, service::STATUS_EVENT;
    DrMsg => service::DR, service::DR_EVENT;
);

impl<T: Message> EventPublisher<T> {
    /// The publisher of `T`'s service (and its wake-up event).
    pub fn open(node: &Node<ipc::Service>) -> Result<Self, IpcError> {
        Self::new(node, T::SERVICE, T::EVENT)
    }
}

impl<T: Message> EventSubscriber<T> {
    /// A subscriber of `T`'s service with a listener on its wake-up event.
    pub fn open(node: &Node<ipc::Service>) -> Result<Self, IpcError> {
        Self::new(node, T::SERVICE, T::EVENT)
    }

    /// A subscriber of `T`'s service without a listener (drained when the
    /// process wakes for something else).
    pub fn open_polling(node: &Node<ipc::Service>) -> Result<Self, IpcError> {
        Self::polling(node, T::SERVICE)
    }
}
