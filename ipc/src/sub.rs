//! The receiving side: a typed subscriber paired with a listener on the
//! service's event, so a process sleeps on a WaitSet instead of polling, and
//! a sequence-number tracker that counts what the publisher sent but this
//! subscriber never saw.
use crate::{buffer_of, open_pubsub, IpcError, Sequenced};
use iceoryx2::port::listener::Listener;
use iceoryx2::port::subscriber::Subscriber;
use iceoryx2::prelude::*;
use std::cell::Cell;

/// What one sequence number says about the stream.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SeqVerdict {
    /// The next sample (possibly after a gap, counted in `lost`).
    New,
    /// The same number again: drop it.
    Duplicate,
    /// The number went back: the publisher restarted (counted, accepted).
    Restart,
}

/// Counts losses, duplicates and publisher restarts from sequence numbers.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct SeqTracker {
    last: Option<u64>,
    /// Samples accepted.
    pub received: u64,
    /// Samples lost (gaps in the numbers).
    pub lost: u64,
    /// Duplicates dropped.
    pub duplicates: u64,
    /// Publisher restarts (numbers went back).
    pub restarts: u64,
}

impl SeqTracker {
    /// Judge `seq` and update the counters.
    pub fn observe(&mut self, seq: u64) -> SeqVerdict {
        let v = match self.last {
            None => SeqVerdict::New,
            Some(last) if seq == last => SeqVerdict::Duplicate,
            Some(last) if seq < last => SeqVerdict::Restart,
            Some(last) => {
                self.lost += seq - last - 1;
                SeqVerdict::New
            }
        };
        match v {
            SeqVerdict::Duplicate => self.duplicates += 1,
            SeqVerdict::Restart => self.restarts += 1,
            SeqVerdict::New => {}
        }
        if v != SeqVerdict::Duplicate {
            self.last = Some(seq);
            self.received += 1;
        }
        v
    }
}

/// A subscriber of `service` and (unless polling) a listener on `event`.
pub struct EventSubscriber<T: std::fmt::Debug + ZeroCopySend + Copy + 'static> {
    name: String,
    sub: Subscriber<ipc::Service, T, ()>,
    listener: Option<Listener<ipc::Service>>,
    seq: Cell<SeqTracker>,
}

impl<T: std::fmt::Debug + ZeroCopySend + Copy + Sequenced + 'static> EventSubscriber<T> {
    /// Open `service` (with the system QoS) and its `event` service.
    pub fn new(node: &Node<ipc::Service>, service: &str, event: &str) -> Result<Self, IpcError> {
        let mut s = Self::polling(node, service)?;
        let ev_name = ServiceName::new(event).map_err(|e| IpcError::Config {
            field: "service name",
            reason: format!("{event}: {e:?}"),
        })?;
        let listener = node
            .service_builder(&ev_name)
            .event()
            .open_or_create()
            .map_err(|e| IpcError::Service(event.into(), format!("{e:?}")))?
            .listener_builder()
            .create()
            .map_err(|e| IpcError::Port(event.into(), format!("{e:?}")))?;
        s.listener = Some(listener);
        Ok(s)
    }

    /// Open `service` without a listener, for a process that polls on a
    /// timer (the logger): publishers then have one wake-up less to send per
    /// sample, and the poller is not woken per sample.
    pub fn polling(node: &Node<ipc::Service>, service: &str) -> Result<Self, IpcError> {
        let sub = open_pubsub::<T>(node, service)?
            .subscriber_builder()
            .buffer_size(buffer_of(node))
            .create()
            .map_err(|e| IpcError::Port(service.into(), format!("{e:?}")))?;
        Ok(Self {
            name: service.into(),
            sub,
            listener: None,
            seq: Cell::new(SeqTracker::default()),
        })
    }

    /// The listener, to attach to a WaitSet (None when polling).
    pub fn listener(&self) -> Option<&Listener<ipc::Service>> {
        self.listener.as_ref()
    }

    /// Consume pending wake-ups (call after the WaitSet reports this listener).
    pub fn drain_events(&self) {
        if let Some(l) = &self.listener {
            let _ = l.try_wait(|_| {});
        }
    }

    /// The next sample that is not a duplicate, copied out of shared memory.
    /// (`&self`, so the listener can stay attached to a WaitSet meanwhile.)
    pub fn receive(&self) -> Result<Option<T>, IpcError> {
        loop {
            let Some(s) = self
                .sub
                .receive()
                .map_err(|e| IpcError::Receive(self.name.clone(), format!("{e:?}")))?
            else {
                return Ok(None);
            };
            let v = *s;
            let mut t = self.seq.get();
            let verdict = t.observe(v.seq());
            self.seq.set(t);
            if verdict != SeqVerdict::Duplicate {
                return Ok(Some(v));
            }
        }
    }

    /// Loss accounting of this subscription.
    pub fn seq(&self) -> SeqTracker {
        self.seq.get()
    }

    /// Service name.
    pub fn name(&self) -> &str {
        &self.name
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tracker_counts_gaps_duplicates_and_restarts() {
        let mut t = SeqTracker::default();
        let v: Vec<_> = [0, 1, 1, 4, 5, 0, 1]
            .iter()
            .map(|&s| t.observe(s))
            .collect();
        use SeqVerdict::*;
        assert_eq!(v, [New, New, Duplicate, New, New, Restart, New]);
        assert_eq!((t.received, t.lost, t.duplicates, t.restarts), (6, 2, 1, 1));
    }
}
