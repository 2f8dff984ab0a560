//! # ldvnav-client: read ldv-nav's services from another onboard app
//!
//! ```no_run
//! use ldvnav_client::Client;
//! use ldvnav_types::ImuSample;
//! let client = Client::new("my-app").unwrap();
//! let mut imu = client.subscribe::<ImuSample>().unwrap();
//! if let Some(s) = imu.latest().unwrap() {
//!     println!("seq {} t {} ns, lost so far {}", s.seq, s.t_ns, imu.lost());
//! }
//! ```
//! Subscriptions count lost samples from gaps in the publishers' sequence
//! numbers (a slow reader loses its oldest samples; it never blocks a publisher).
#![forbid(unsafe_code)]
use driver_common::{node, EventSubscriber, IpcError, IpcSettings, Sequenced};
use iceoryx2::prelude::{ipc, Node, ZeroCopySend};
use ldvnav_types::{
    service, CalibrationMsg, DrMsg, DriverStatus, FusionStatus, ImuSample, LdvSample, NavStateMsg,
    VelocityMsg,
};
use thiserror::Error;

/// The one error type of the client.
#[derive(Debug, Error)]
pub enum ClientError {
    /// Setting up or using iceoryx2 failed (receive errors name the service).
    #[error(transparent)]
    Ipc(#[from] IpcError),
}

/// A message type with its service.
pub trait Message: Copy + std::fmt::Debug + ZeroCopySend + Sequenced + 'static {
    /// Its service name.
    const SERVICE: &'static str;
    /// Its wake-up event service.
    const EVENT: &'static str;
}

macro_rules! message {
    ($($t:ty => $s:expr, $e:expr);* $(;)?) => {$(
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

/// A connection to the system (its iceoryx2 prefix from `LDVNAV_IPC_PREFIX`).
pub struct Client {
    node: Node<ipc::Service>,
}

impl Client {
    /// Connect as `app_name`.
    pub fn new(app_name: &str) -> Result<Self, ClientError> {
        Ok(Self {
            node: node(&IpcSettings::from_env(app_name)?)?,
        })
    }

    /// Connect with explicit settings (tests, several systems on one host).
    pub fn with_settings(s: &IpcSettings) -> Result<Self, ClientError> {
        Ok(Self { node: node(s)? })
    }

    /// Subscribe to `T`'s service (and its wake-up event).
    pub fn subscribe<T: Message>(&self) -> Result<Subscription<T>, ClientError> {
        Ok(Subscription {
            sub: EventSubscriber::new(&self.node, T::SERVICE, T::EVENT)?,
            latest: None,
        })
    }
}

/// A typed subscription that counts losses: the system's own
/// [`EventSubscriber`] (duplicates dropped, gaps and publisher restarts
/// counted), plus the newest sample seen.
pub struct Subscription<T: Message> {
    sub: EventSubscriber<T>,
    latest: Option<T>,
}

impl<T: Message> Subscription<T> {
    /// The next sample in order, if one is waiting (duplicates dropped; a
    /// restarted publisher starting again at 0 is not a loss).
    pub fn try_next(&mut self) -> Result<Option<T>, ClientError> {
        let v = self.sub.receive()?;
        if v.is_some() {
            self.latest = v;
        }
        Ok(v)
    }

    /// Drain what is waiting and return the newest sample seen so far.
    pub fn latest(&mut self) -> Result<Option<T>, ClientError> {
        while self.try_next()?.is_some() {}
        Ok(self.latest)
    }

    /// Samples lost so far (gaps in the sequence numbers).
    pub fn lost(&self) -> u64 {
        self.sub.seq().lost
    }

    /// Samples received so far.
    pub fn received(&self) -> u64 {
        self.sub.seq().received
    }

    /// Publisher restarts seen (sequence numbers started again).
    pub fn restarts(&self) -> u64 {
        self.sub.seq().restarts
    }

    /// The underlying subscriber, to attach to a WaitSet
    /// (`driver_common::{waitset, attach, wait_once}`) instead of polling.
    pub fn waker(&self) -> &dyn driver_common::Wakeable {
        &self.sub
    }
}
