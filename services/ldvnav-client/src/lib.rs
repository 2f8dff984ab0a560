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
use driver_common::{node, subscriber, IpcError, IpcSettings, SeqTracker, Sequenced};
use iceoryx2::prelude::{ipc, Node, ZeroCopySend};
use ldvnav_types::{
    service, CalibrationMsg, DrMsg, DriverStatus, FusionStatus, ImuSample, LdvSample, NavStateMsg,
    VelocityMsg,
};
use thiserror::Error;

/// The one error type of the client.
#[derive(Debug, Error)]
pub enum ClientError {
    /// Setting up or using iceoryx2 failed.
    #[error(transparent)]
    Ipc(#[from] IpcError),
    /// Receiving failed.
    #[error("receive on '{0}': {1}")]
    Receive(&'static str, String),
}

/// A message type with its service.
pub trait Message: Copy + std::fmt::Debug + ZeroCopySend + Sequenced + 'static {
    /// Its service name.
    const SERVICE: &'static str;
}

macro_rules! message {
    ($($t:ty => $s:expr),* $(,)?) => {$(
        impl Message for $t {
            const SERVICE: &'static str = $s;
        }
    )*};
}
message!(
    ImuSample => service::IMU,
    LdvSample => service::LDV,
    DriverStatus => service::DRIVER_STATUS,
    VelocityMsg => service::VELOCITY,
    NavStateMsg => service::NAV,
    CalibrationMsg => service::CALIBRATION,
    FusionStatus => service::STATUS,
    DrMsg => service::DR,
);

/// A connection to the system (its iceoryx2 prefix from `LDVNAV_IPC_PREFIX`).
pub struct Client {
    node: Node<ipc::Service>,
}

impl Client {
    /// Connect as `app_name`.
    pub fn new(app_name: &str) -> Result<Self, ClientError> {
        Ok(Self {
            node: node(&IpcSettings::from_env(app_name))?,
        })
    }

    /// Connect with explicit settings (tests, several systems on one host).
    pub fn with_settings(s: &IpcSettings) -> Result<Self, ClientError> {
        Ok(Self { node: node(s)? })
    }

    /// Subscribe to `T`'s service.
    pub fn subscribe<T: Message>(&self) -> Result<Subscription<T>, ClientError> {
        Ok(Subscription {
            sub: subscriber::<T>(&self.node, T::SERVICE)?,
            seq: SeqTracker::default(),
            latest: None,
        })
    }
}

/// A typed subscription that counts losses.
pub struct Subscription<T: Message> {
    sub: iceoryx2::port::subscriber::Subscriber<ipc::Service, T, ()>,
    seq: SeqTracker,
    latest: Option<T>,
}

impl<T: Message> Subscription<T> {
    /// The next sample in order, if one is waiting (duplicates dropped; a
    /// restarted publisher starting again at 0 is not a loss).
    pub fn try_next(&mut self) -> Result<Option<T>, ClientError> {
        loop {
            let Some(s) = self
                .sub
                .receive()
                .map_err(|e| ClientError::Receive(T::SERVICE, format!("{e:?}")))?
            else {
                return Ok(None);
            };
            let v = *s;
            if self.seq.observe(v.seq()) != driver_common::SeqVerdict::Duplicate {
                self.latest = Some(v);
                return Ok(Some(v));
            }
        }
    }

    /// Drain what is waiting and return the newest sample seen so far.
    pub fn latest(&mut self) -> Result<Option<T>, ClientError> {
        while self.try_next()?.is_some() {}
        Ok(self.latest)
    }

    /// Samples lost so far (gaps in the sequence numbers).
    pub fn lost(&self) -> u64 {
        self.seq.lost
    }

    /// Samples received so far.
    pub fn received(&self) -> u64 {
        self.seq.received
    }

    /// Publisher restarts seen (sequence numbers started again).
    pub fn restarts(&self) -> u64 {
        self.seq.restarts
    }
}
