//! # ldvnav-ipc: how ldv-nav's processes and apps meet over iceoryx2
//!
//! The node (with a configurable prefix and root so that systems, and test
//! runs, cannot see each other), the one QoS of every service, a publisher
//! that numbers samples and wakes subscribers through an event service, the
//! subscriber that counts what it lost, the WaitSet step, the pairing of
//! each message type with its services ([`Message`]), cleaning a system's
//! leftovers, and the CLOCK_MONOTONIC reception clock. No sd-notify, no
//! journald: apps link this and the types only (daemons add `ldvnav-daemon`).
#![forbid(unsafe_code)]
use iceoryx2::node::{NodeState, NodeView, NodeWaitFailure};
use iceoryx2::port::backpressure_strategy::BackpressureStrategy;
use iceoryx2::port::notifier::Notifier;
use iceoryx2::port::publisher::Publisher;
use iceoryx2::port::update_connections::UpdateConnections;
use iceoryx2::port::{BackpressureAction, BackpressureInfo};
use iceoryx2::prelude::*;
use thiserror::Error;

mod leftovers;
mod message;
mod sub;
mod wait;
pub use leftovers::{remove_leftovers, Leftovers, SHARED_PREFIX};
pub use message::{Message, Sequenced};
pub use sub::{EventSubscriber, SeqTracker, SeqVerdict};
pub use wait::{attach, wait_once, waitset, Wakeable};

/// Errors of the IPC shell; each names what failed.
#[derive(Debug, Error)]
pub enum IpcError {
    /// The node could not be created.
    #[error("iceoryx2 node '{0}': {1}")]
    Node(String, String),
    /// A service could not be opened or created.
    #[error("iceoryx2 service '{0}': {1}")]
    Service(String, String),
    /// A port could not be created.
    #[error("iceoryx2 port on '{0}': {1}")]
    Port(String, String),
    /// Sending failed.
    #[error("iceoryx2 send on '{0}': {1}")]
    Send(String, String),
    /// Receiving failed.
    #[error("iceoryx2 receive on '{0}': {1}")]
    Receive(String, String),
    /// A configuration value is invalid.
    #[error("invalid {field}: {reason}")]
    Config { field: &'static str, reason: String },
}

/// Where the processes of one system meet.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct IpcSettings {
    /// Node name of this process.
    pub node_name: String,
    /// iceoryx2 resource prefix (default `iox2_`); tests give every run its own.
    pub prefix: String,
    /// iceoryx2 root directory (its node and service files); None: iceoryx2's
    /// default `/tmp/iceoryx2`, which breaks under systemd's `PrivateTmp`.
    pub root: Option<String>,
    /// Back-pressure instead of safe overflow (docs/messages.md, "QoS"): a
    /// publisher waits for a subscriber with a full buffer instead of
    /// overwriting its oldest sample. For replays "as fast as the
    /// subscribers take it"; every process of the system must agree.
    pub backpressure: bool,
    /// Samples each subscriber's buffer holds (default [`SUBSCRIBER_BUFFER`]):
    /// how long a stalled subscriber can fall behind before it loses its
    /// oldest samples. Every process of the system must agree: a process
    /// asking for more than the services were created with cannot open them.
    pub buffer: usize,
}

impl IpcSettings {
    /// From the environment: `LDVNAV_IPC_PREFIX` (default `iox2_`),
    /// `LDVNAV_IPC_ROOT`, `LDVNAV_IPC_BACKPRESSURE` (`0` or `1`, default 0),
    /// `LDVNAV_IPC_BUFFER` (samples, [`BUFFER_RANGE`], default
    /// [`SUBSCRIBER_BUFFER`]).
    pub fn from_env(node_name: &str) -> Result<Self, IpcError> {
        let backpressure = match std::env::var("LDVNAV_IPC_BACKPRESSURE").as_deref() {
            Err(_) | Ok("") | Ok("0") => false,
            Ok("1") => true,
            Ok(v) => {
                return Err(IpcError::Config {
                    field: "LDVNAV_IPC_BACKPRESSURE",
                    reason: format!("'{v}': must be 0 or 1"),
                })
            }
        };
        let buffer = match std::env::var("LDVNAV_IPC_BUFFER").as_deref() {
            Err(_) | Ok("") => SUBSCRIBER_BUFFER,
            Ok(v) => v
                .parse::<usize>()
                .ok()
                .filter(|b| BUFFER_RANGE.contains(b))
                .ok_or_else(|| IpcError::Config {
                    field: "LDVNAV_IPC_BUFFER",
                    reason: format!(
                        "'{v}': must be a whole number of samples in {}..={}",
                        BUFFER_RANGE.start(),
                        BUFFER_RANGE.end()
                    ),
                })?,
        };
        Ok(Self {
            node_name: node_name.into(),
            prefix: std::env::var("LDVNAV_IPC_PREFIX").unwrap_or_else(|_| "iox2_".into()),
            root: std::env::var("LDVNAV_IPC_ROOT")
                .ok()
                .filter(|r| !r.is_empty()),
            backpressure,
            buffer,
        })
    }
}

fn ipc_config(s: &IpcSettings) -> Result<Config, IpcError> {
    let mut config = Config::default();
    config.global.prefix = FileName::new(s.prefix.as_bytes()).map_err(|e| IpcError::Config {
        field: "ipc.prefix",
        reason: format!("{e:?}"),
    })?;
    if let Some(root) = &s.root {
        // iceoryx2 joins file names to the root directly: it must end in '/'.
        let root = if root.ends_with('/') {
            root.clone()
        } else {
            format!("{root}/")
        };
        let p = iceoryx2::prelude::Path::new(root.as_bytes()).map_err(|e| IpcError::Config {
            field: "ipc.root (LDVNAV_IPC_ROOT)",
            reason: format!("{root}: {e:?}"),
        })?;
        config.global.set_root_path(&p);
    }
    Ok(config)
}

/// Create the node; stale resources of crashed nodes with the same prefix are cleaned first.
pub fn node(s: &IpcSettings) -> Result<Node<ipc::Service>, IpcError> {
    let mut config = ipc_config(s)?;
    if !BUFFER_RANGE.contains(&s.buffer) {
        return Err(IpcError::Config {
            field: "ipc.buffer",
            reason: format!("{} samples: not in {BUFFER_RANGE:?}", s.buffer),
        });
    }
    config.defaults.publish_subscribe.subscriber_max_buffer_size = s.buffer;
    if s.backpressure {
        let d = &mut config.defaults.publish_subscribe;
        d.enable_safe_overflow = false;
        d.backpressure_strategy = BackpressureStrategy::RetryUntilDelivered;
    }
    let name = NodeName::new(&s.node_name).map_err(|e| IpcError::Config {
        field: "ipc.node_name",
        reason: format!("{e:?}"),
    })?;
    let node = NodeBuilder::new()
        .name(&name)
        .config(&config)
        .create::<ipc::Service>()
        .map_err(|e| IpcError::Node(s.node_name.clone(), format!("{e:?}")))?;
    // Dead-node cleanup: removes only resources whose owner process is gone.
    let _ = node.try_cleanup_dead_nodes();
    Ok(node)
}

/// [`node`] for one of the system's own long-running processes (drivers,
/// daemons): with SIGTERM / SIGINT caught from now on, reported at its next
/// wait. An app's [`node`] keeps the default actions until it first waits
/// on the node or a WaitSet (iceoryx2's behaviour), so a polling app still
/// ends on Ctrl-C.
pub fn service_node(s: &IpcSettings) -> Result<Node<ipc::Service>, IpcError> {
    let node = node(s)?;
    catch_termination(&node)?;
    Ok(node)
}

/// Installs iceoryx2's SIGTERM / SIGINT handler now ([`service_node`]).
/// iceoryx2 installs it lazily, at the first wait on a node or a WaitSet;
/// until then a SIGTERM kills the process with the default action: no last
/// status, no exit line (seen in CI: the vcan driver, busy with every frame
/// of a 400-frame replay, had not waited yet when the test stopped it). A
/// termination request this first check catches (one that arrived in the
/// instant after the handler went in; iceoryx2 reports SIGTERM and SIGINT
/// alike) is raised again as SIGTERM, so the process's own next wait sees
/// it. An `Interrupt` is an interrupted sleep (e.g. SIGCONT), not a request.
fn catch_termination(node: &Node<ipc::Service>) -> Result<(), IpcError> {
    use nix::sys::signal::{raise, Signal};
    match node.wait(std::time::Duration::ZERO) {
        Ok(()) | Err(NodeWaitFailure::Interrupt) => Ok(()),
        Err(NodeWaitFailure::TerminationRequest) => raise(Signal::SIGTERM)
            .map_err(|e| IpcError::Node("signal handler".into(), format!("raise: {e}"))),
    }
}

/// The iceoryx2 nodes under one prefix, by state.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct NodeCensus {
    /// Names of the nodes whose process is alive.
    pub alive: Vec<String>,
    /// Nodes whose process died without cleaning up (stale resources).
    pub dead: usize,
    /// Nodes that could not be judged (permissions, inconsistent files).
    pub other: usize,
}

/// Count the nodes of the system under `s`'s prefix and root.
pub fn census(s: &IpcSettings) -> Result<NodeCensus, IpcError> {
    let config = ipc_config(s)?;
    let mut c = NodeCensus::default();
    Node::<ipc::Service>::list(&config, |state| {
        match state {
            NodeState::Alive(v) => c.alive.push(
                v.details()
                    .as_ref()
                    .map(|d| d.name().as_str().to_string())
                    .unwrap_or_default(),
            ),
            NodeState::Dead(_) => c.dead += 1,
            _ => c.other += 1,
        }
        CallbackProgression::Continue
    })
    .map_err(|e| IpcError::Node("list".into(), format!("{e:?}")))?;
    c.alive.sort();
    Ok(c)
}

/// Port factory of a publish-subscribe service with the system's QoS, the
/// one place it is set (docs/messages.md): every publisher and subscriber
/// must open the service with the same settings.
pub fn open_pubsub<T: std::fmt::Debug + ZeroCopySend + 'static>(
    node: &Node<ipc::Service>,
    service: &str,
) -> Result<
    iceoryx2::service::port_factory::publish_subscribe::PortFactory<ipc::Service, T, ()>,
    IpcError,
> {
    let name = ServiceName::new(service).map_err(|e| IpcError::Config {
        field: "service name",
        reason: format!("{service}: {e:?}"),
    })?;
    node.service_builder(&name)
        .publish_subscribe::<T>()
        .subscriber_max_buffer_size(buffer_of(node))
        .history_size(0)
        .max_subscribers(16)
        .max_publishers(2)
        .enable_safe_overflow(
            node.config()
                .defaults
                .publish_subscribe
                .enable_safe_overflow,
        )
        .open_or_create()
        .map_err(|e| IpcError::Service(service.into(), format!("{e:?}")))
}

/// A typed publisher that wakes subscribers through `<service>/event`.
pub struct EventPublisher<T: std::fmt::Debug + ZeroCopySend + 'static> {
    name: String,
    publisher: Publisher<ipc::Service, T, ()>,
    notifier: Notifier<ipc::Service>,
    /// Next sequence number.
    pub next_seq: u64,
}

/// Longest a publisher waits for one subscriber under back-pressure.
pub const BACKPRESSURE_MAX_WAIT: std::time::Duration = std::time::Duration::from_secs(2);

/// Default buffer of every subscriber, samples: 2 s of 200 Hz data.
pub const SUBSCRIBER_BUFFER: usize = 400;

/// Subscriber buffers [`IpcSettings::buffer`] may ask for.
pub const BUFFER_RANGE: std::ops::RangeInclusive<usize> = 16..=20_000;

/// The subscriber buffer of the system `node` belongs to (its settings).
pub fn buffer_of(node: &Node<ipc::Service>) -> usize {
    node.config()
        .defaults
        .publish_subscribe
        .subscriber_max_buffer_size
}

impl<T: std::fmt::Debug + ZeroCopySend + Copy + 'static> EventPublisher<T> {
    /// Open or create `service` and `service` + `/event`.
    pub fn new(node: &Node<ipc::Service>, service: &str, event: &str) -> Result<Self, IpcError> {
        let sn = |n: &str| {
            ServiceName::new(n).map_err(|e| IpcError::Config {
                field: "service name",
                reason: format!("{n}: {e:?}"),
            })
        };
        let ps = open_pubsub::<T>(node, service)?;
        let publisher = ps
            .publisher_builder()
            // Back-pressure (if the system runs with it) waits at most this
            // long for one subscriber; then that subscriber misses the sample
            // (it counts the gap), so a hung process cannot stop the others.
            .set_backpressure_handler(|info: &BackpressureInfo| {
                if info.elapsed_time > BACKPRESSURE_MAX_WAIT {
                    BackpressureAction::DiscardData
                } else {
                    BackpressureAction::Retry
                }
            })
            .create()
            .map_err(|e| IpcError::Port(service.into(), format!("{e:?}")))?;
        let ev = node
            .service_builder(&sn(event)?)
            .event()
            .open_or_create()
            .map_err(|e| IpcError::Service(event.into(), format!("{e:?}")))?;
        let notifier = ev
            .notifier_builder()
            .create()
            .map_err(|e| IpcError::Port(event.into(), format!("{e:?}")))?;
        Ok(Self {
            name: service.into(),
            publisher,
            notifier,
            next_seq: 0,
        })
    }

    /// Publish one sample by zero-copy loan and wake the subscribers.
    /// `fill` gets the sequence number to put in the message.
    pub fn publish(&mut self, fill: impl FnOnce(u64) -> T) -> Result<(), IpcError> {
        let msg = fill(self.next_seq);
        let sample = self
            .publisher
            .loan_uninit()
            .map_err(|e| IpcError::Send(self.name.clone(), format!("{e:?}")))?;
        sample
            .write_payload(msg)
            .send()
            .map_err(|e| IpcError::Send(self.name.clone(), format!("{e:?}")))?;
        self.next_seq += 1;
        let _ = self.notifier.notify();
        Ok(())
    }

    /// Let late subscribers connect (call on a timer).
    pub fn update_connections(&self) {
        let _ = self.publisher.update_connections();
    }
}

/// CLOCK_MONOTONIC now, ns.
pub fn monotonic_ns() -> u64 {
    match nix::time::clock_gettime(nix::time::ClockId::CLOCK_MONOTONIC) {
        Ok(t) => (t.tv_sec() as u64) * 1_000_000_000 + t.tv_nsec() as u64,
        Err(_) => 0,
    }
}

/// A subscriber of `service` with the publishers' QoS (the service must be
/// opened with compatible settings).
pub fn subscriber<T: std::fmt::Debug + ZeroCopySend + Copy + 'static>(
    node: &Node<ipc::Service>,
    service: &str,
) -> Result<iceoryx2::port::subscriber::Subscriber<ipc::Service, T, ()>, IpcError> {
    let ps = open_pubsub::<T>(node, service)?;
    ps.subscriber_builder()
        .buffer_size(buffer_of(node))
        .create()
        .map_err(|e| IpcError::Port(service.into(), format!("{e:?}")))
}
