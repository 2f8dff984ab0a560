//! `ldvnav-foxglove`: the live view of a running ldv-nav system in Foxglove
//! (docs/services.md, "Foxglove"). Polling iceoryx2 subscribers of fusiond's
//! and deadreckond's outputs and of the statuses (no listener on the fast
//! streams, so the publishers send no wake-up for it and never wait for it
//! unless the system runs with back-pressure, where it drains every
//! `--poll-ms`); the messages go through `ldvnav_views` to the Foxglove
//! SDK's WebSocket server (protocol `foxglove.websocket.v1`), encoded only
//! for channels a viewer has subscribed; viewers connect to the public port,
//! relayed to the SDK server by `relay` (either name of the protocol,
//! `foxglove.sdk.v1` or `foxglove.websocket.v1`). It sleeps on a WaitSet woken by the
//! 1 Hz statuses and every `--poll-ms`.
#![forbid(unsafe_code)]
mod relay;

use anyhow::{Context, Result};
use clap::Parser;
use foxglove::{ChannelBuilder, PartialMetadata, RawChannel, Schema, WebSocketServer};
use iceoryx2::prelude::*;
use ldvnav_daemon::{init_logging, SystemdNotifier};
use ldvnav_foxglove::{wall_ns, Forwarder, Settings};
use ldvnav_ipc::{
    attach, monotonic_ns, service_node, wait_once, waitset, EventSubscriber, IpcSettings, Message,
    Wakeable,
};
use ldvnav_log::Record;
use ldvnav_types::*;
use std::io::Write;
use std::sync::Arc;

#[derive(Parser, Debug)]
#[command(
    name = "ldvnav-foxglove",
    version,
    about = "ldv-nav live view for Foxglove"
)]
struct Cli {
    /// Address to listen on (default: this host only; 0.0.0.0 for the
    /// vehicle's network).
    #[arg(long, default_value = "127.0.0.1")]
    host: String,
    /// TCP port (0: any free one; the address is printed at start).
    #[arg(long, default_value_t = 8765)]
    port: u16,
    /// Most messages per second of each position, pose, velocity and
    /// calibration channel, Hz.
    #[arg(long, default_value_t = ldvnav_views::geo::DEFAULT_RATE_HZ)]
    rate_hz: f64,
    /// Subscriptions drained this often, ms.
    #[arg(long, default_value_t = 50)]
    poll_ms: u64,
}

/// One subscribed service, its messages as log records.
trait Feed: Wakeable {
    /// Push what is waiting; returns how many messages.
    fn drain(&self, out: &mut dyn FnMut(&Record, u64)) -> Result<u64>;
    fn lost(&self) -> u64;
    fn name(&self) -> &str;
}

struct Sub<T: Message> {
    sub: EventSubscriber<T>,
    wrap: fn(T) -> Record,
    t_ns: fn(&T) -> u64,
}

impl<T: Message> Wakeable for Sub<T> {
    fn listener(&self) -> Option<&iceoryx2::port::listener::Listener<ipc::Service>> {
        self.sub.listener()
    }
    fn drain_events(&self) {
        self.sub.drain_events()
    }
}

impl<T: Message> Feed for Sub<T> {
    fn drain(&self, out: &mut dyn FnMut(&Record, u64)) -> Result<u64> {
        let mut n = 0;
        while let Some(m) = self.sub.receive()? {
            out(&(self.wrap)(m), (self.t_ns)(&m));
            n += 1;
        }
        Ok(n)
    }
    fn lost(&self) -> u64 {
        self.sub.seq().lost
    }
    fn name(&self) -> &str {
        self.sub.name()
    }
}

/// A subscription; `wake`: with a listener (the 1 Hz statuses only).
fn feed<T: Message>(
    node: &Node<ipc::Service>,
    wake: bool,
    wrap: fn(T) -> Record,
    t_ns: fn(&T) -> u64,
) -> Result<Box<dyn Feed>> {
    let sub = if wake {
        EventSubscriber::<T>::open(node)?
    } else {
        EventSubscriber::<T>::open_polling(node)?
    };
    Ok(Box::new(Sub { sub, wrap, t_ns }))
}

fn wall_now_ns() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_nanos() as u64)
        .unwrap_or(0)
}

fn run(cli: &Cli) -> Result<()> {
    let set = Settings {
        host: cli.host.clone(),
        port: cli.port,
        rate_hz: cli.rate_hz,
        poll_ms: cli.poll_ms,
    };
    set.check()?;
    let node = service_node(&IpcSettings::from_env("ldvnav-foxglove")?)?;
    let feeds: Vec<Box<dyn Feed>> = vec![
        feed::<NavStateMsg>(&node, false, Record::Nav, |m| m.t_ns)?,
        feed::<DrMsg>(&node, false, Record::Dr, |m| m.t_ns)?,
        feed::<VelocityMsg>(&node, false, Record::Velocity, |m| m.t_ns)?,
        feed::<CalibrationMsg>(&node, false, Record::Calibration, |m| m.t_ns)?,
        feed::<FusionStatus>(&node, true, Record::FusionStatus, |m| m.t_ns)?,
        feed::<DriverStatus>(&node, true, Record::DriverStatus, |m| m.t_ns)?,
    ];
    // One worker thread is plenty for a few viewers at 10 Hz a channel.
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .thread_name("ldvnav-foxglove-ws")
        .enable_all()
        .build()
        .context("tokio runtime")?;
    let channels: Vec<Arc<RawChannel>> = ldvnav_views::channels()
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let schema = serde_json::to_vec(&ldvnav_views::channel_schema(i))?;
            ChannelBuilder::new(c.topic)
                .message_encoding("json")
                .schema(Schema::new(c.schema, "jsonschema", schema))
                .build_raw()
                .with_context(|| format!("channel {}", c.topic))
        })
        .collect::<Result<_>>()?;
    // The SDK's server on a loopback port of its own; viewers come through
    // the public port's relay.
    let server = WebSocketServer::new()
        .name("ldv-nav")
        .bind("127.0.0.1", 0)
        .tokio_runtime(rt.handle())
        .start_blocking()
        .context("starting the Foxglove SDK's WebSocket server")?;
    let public = rt
        .block_on(tokio::net::TcpListener::bind((set.host.as_str(), set.port)))
        .with_context(|| format!("listening on {}:{} (--host, --port)", set.host, set.port))?;
    let url = format!("ws://{}:{}", set.host, public.local_addr()?.port());
    rt.spawn(relay::serve(public, server.port()));
    println!("ldvnav-foxglove: serving {url}");
    std::io::stdout().flush()?;
    tracing::info!("serving {url} ({} channels)", channels.len());

    let ws = waitset()?;
    let waking: Vec<&dyn Feed> = feeds
        .iter()
        .map(|f| f.as_ref())
        .filter(|f| f.listener().is_some())
        .collect();
    let mut guards = Vec::new();
    for f in &waking {
        guards.push(attach(&ws, *f)?);
    }
    let attached: Vec<(&_, &dyn Wakeable)> = guards
        .iter()
        .zip(&waking)
        .map(|(g, f)| (g, *f as &dyn Wakeable))
        .collect();
    let mut fwd = Forwarder::new(set.rate_hz);
    let mut sd = SystemdNotifier::new();
    sd.ready();
    while wait_once(&ws, &attached, set.poll()) {
        let (mono, wall) = (monotonic_ns(), wall_now_ns());
        for f in &feeds {
            f.drain(&mut |r, t_ns| {
                fwd.push(
                    r,
                    wall_ns(t_ns, mono, wall),
                    |c| channels[c].has_sinks(),
                    |c, bytes, t| {
                        channels[c].log_with_meta(bytes, PartialMetadata::with_log_time(t))
                    },
                )
            })?;
        }
        sd.ping();
    }
    sd.stopping();
    server.stop().wait_blocking();
    let sent: Vec<String> = ldvnav_views::channels()
        .iter()
        .zip(fwd.sent)
        .map(|(c, n)| format!("{} {n}", c.topic))
        .collect();
    let lost: Vec<String> = feeds
        .iter()
        .map(|f| format!("{} {}", f.name(), f.lost()))
        .collect();
    println!(
        "ldvnav-foxglove: {} messages in, sent: {}; lost: {}",
        fwd.records,
        sent.join(", "),
        lost.join(", ")
    );
    Ok(())
}

fn main() -> Result<()> {
    init_logging();
    run(&Cli::parse())
}
