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
use driver_common::{node, subscriber, IpcError, IpcSettings};
use iceoryx2::prelude::{ipc, Node, ZeroCopySend};
use ldvnav_types::{service, DriverStatus, ImuSample, LdvSample};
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

/// A message type with its service and sequence number.
pub trait Message: Copy + std::fmt::Debug + ZeroCopySend + 'static {
    /// Its service name.
    const SERVICE: &'static str;
    /// Its sequence number.
    fn seq(&self) -> u64;
}

impl Message for ImuSample {
    const SERVICE: &'static str = service::IMU;
    fn seq(&self) -> u64 {
        self.seq
    }
}

impl Message for LdvSample {
    const SERVICE: &'static str = service::LDV;
    fn seq(&self) -> u64 {
        self.seq
    }
}

impl Message for DriverStatus {
    const SERVICE: &'static str = service::DRIVER_STATUS;
    fn seq(&self) -> u64 {
        self.seq
    }
}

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
            last_seq: None,
            lost: 0,
            latest: None,
            received: 0,
        })
    }
}

/// A typed subscription that counts losses.
pub struct Subscription<T: Message> {
    sub: iceoryx2::port::subscriber::Subscriber<ipc::Service, T, ()>,
    last_seq: Option<u64>,
    lost: u64,
    latest: Option<T>,
    received: u64,
}

impl<T: Message> Subscription<T> {
    /// The next sample in order, if one is waiting.
    pub fn try_next(&mut self) -> Result<Option<T>, ClientError> {
        let Some(s) = self
            .sub
            .receive()
            .map_err(|e| ClientError::Receive(T::SERVICE, format!("{e:?}")))?
        else {
            return Ok(None);
        };
        let v = *s;
        if let Some(last) = self.last_seq {
            // A restarted publisher starts again at 0: not a loss.
            if v.seq() > last + 1 {
                self.lost += v.seq() - last - 1;
            }
        }
        self.last_seq = Some(v.seq());
        self.latest = Some(v);
        self.received += 1;
        Ok(Some(v))
    }

    /// Drain what is waiting and return the newest sample seen so far.
    pub fn latest(&mut self) -> Result<Option<T>, ClientError> {
        while self.try_next()?.is_some() {}
        Ok(self.latest)
    }

    /// Samples lost so far (gaps in the sequence numbers).
    pub fn lost(&self) -> u64 {
        self.lost
    }

    /// Samples received so far.
    pub fn received(&self) -> u64 {
        self.received
    }
}
