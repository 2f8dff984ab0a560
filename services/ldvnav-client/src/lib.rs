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
use iceoryx2::prelude::{ipc, Node};
pub use ldvnav_ipc::Message;
use ldvnav_ipc::{node, EventSubscriber, IpcError, IpcSettings};
use thiserror::Error;

/// The one error type of the client.
#[derive(Debug, Error)]
pub enum ClientError {
    /// Setting up or using iceoryx2 failed (receive errors name the service).
    #[error(transparent)]
    Ipc(#[from] IpcError),
}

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
            sub: EventSubscriber::open(&self.node)?,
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
    pub fn waker(&self) -> &dyn ldvnav_ipc::Wakeable {
        &self.sub
    }
}
