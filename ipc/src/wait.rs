//! The one event loop step every service uses: sleep on a WaitSet until a
//! subscribed service notifies (or the timeout passes), consume the
//! wake-ups of the listeners that fired, and tell the caller whether to go
//! on: iceoryx2 turns SIGTERM/SIGINT into the WaitSet's termination result,
//! and a loop that ignored it would make `systemctl stop` wait for SIGKILL.
use crate::IpcError;
use iceoryx2::port::listener::Listener;
use iceoryx2::prelude::*;
use iceoryx2::waitset::{WaitSet, WaitSetGuard, WaitSetRunResult};
use std::time::Duration;

/// Something whose pending wake-ups can be consumed.
pub trait Wakeable {
    /// The listener to attach (None: nothing to wait on).
    fn listener(&self) -> Option<&Listener<ipc::Service>>;
    /// Consume its pending wake-ups.
    fn drain_events(&self);
}

impl<T: std::fmt::Debug + ZeroCopySend + Copy + crate::Sequenced + 'static> Wakeable
    for crate::EventSubscriber<T>
{
    fn listener(&self) -> Option<&Listener<ipc::Service>> {
        crate::EventSubscriber::listener(self)
    }
    fn drain_events(&self) {
        crate::EventSubscriber::drain_events(self)
    }
}

/// A new WaitSet.
pub fn waitset() -> Result<WaitSet<ipc::Service>, IpcError> {
    WaitSetBuilder::new()
        .create::<ipc::Service>()
        .map_err(|e| IpcError::Port("WaitSet".into(), format!("{e:?}")))
}

/// Attach `w`'s listener to `ws`.
pub fn attach<'ws, 'a>(
    ws: &'ws WaitSet<ipc::Service>,
    w: &'a dyn Wakeable,
) -> Result<WaitSetGuard<'ws, 'a, ipc::Service>, IpcError> {
    let l = w.listener().ok_or_else(|| IpcError::Config {
        field: "WaitSet attach",
        reason: "a polling subscriber has no listener".into(),
    })?;
    ws.attach_notification(l)
        .map_err(|e| IpcError::Port("WaitSet attach".into(), format!("{e:?}")))
}

/// Wait up to `timeout`; drain the wake-ups of every attached source that
/// fired. False when the process must stop (SIGTERM/SIGINT, or a WaitSet
/// failure, logged); any other signal only ends this wait.
pub fn wait_once(
    ws: &WaitSet<ipc::Service>,
    attached: &[(&WaitSetGuard<'_, '_, ipc::Service>, &dyn Wakeable)],
    timeout: Duration,
) -> bool {
    let r = ws.wait_and_process_once_with_timeout(
        |id| {
            for (g, w) in attached {
                if id.has_event_from(g) {
                    w.drain_events();
                }
            }
            CallbackProgression::Continue
        },
        timeout,
    );
    match r {
        Ok(WaitSetRunResult::TerminationRequest) => false,
        // EINTR from the wait: any signal, e.g. SIGCONT after SIGSTOP (epoll
        // returns EINTR then even without a handler, signal(7)). Not a reason
        // to stop: SIGTERM and SIGINT are termination requests, which the
        // next call reports.
        Ok(WaitSetRunResult::Interrupt) => true,
        Ok(_) => true,
        Err(e) => {
            tracing::error!("WaitSet: {e:?}");
            false
        }
    }
}
