//! The one source trait of both drivers: a live device or a recording,
//! polled by the shell's single loop ([`crate::Shell`]). A source hands over
//! one input at a time (a CAN frame, a chunk of serial bytes); the shell
//! reads it with [`Source::current`] and gives it to the driver's codec.
use std::borrow::Borrow;
use std::time::Duration;

/// What a poll yields.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Event {
    /// An input is ready in [`Source::current`]. `rx_ns`: its reception time
    /// on CLOCK_MONOTONIC when the source knows it (a live device); `None`
    /// for a recording, which the shell stamps when it hands the input on.
    Ready {
        /// Reception time, CLOCK_MONOTONIC ns.
        rx_ns: Option<u64>,
    },
    /// Nothing now; poll again after this long.
    Idle(Duration),
    /// The link failed (reported once per failure; the source recovers by
    /// itself); poll again after `retry`.
    LinkError {
        /// What failed, for the log.
        what: String,
        /// How long to wait before the next poll.
        retry: Duration,
    },
    /// The source cannot go on (e.g. the capture being recorded cannot be
    /// written): the driver stops with this error.
    Failed(String),
    /// A recording ended.
    End,
}

/// A source of inputs for one driver.
pub trait Source {
    /// One input: a CAN frame, a chunk of serial bytes.
    type Item: ?Sized;
    /// Next event.
    fn poll(&mut self) -> Event;
    /// The input of the last [`Event::Ready`].
    fn current(&self) -> &Self::Item;
    /// Whether the link is up.
    fn is_up(&self) -> bool;
    /// Link failures so far.
    fn link_errors(&self) -> u64;
    /// What the source counted, for the driver's exit line (e.g. "3
    /// unparsable log lines"); empty when there is nothing to say.
    fn summary(&self) -> String {
        String::new()
    }
}

/// A source of inputs held in memory, each with its reception time (`None`:
/// stamped by the shell); then [`Event::End`]. For tests and benches of the
/// real shell and codecs: polling it allocates nothing.
pub struct Scripted<T: ?Sized + ToOwned> {
    items: Vec<(T::Owned, Option<u64>)>,
    next: usize,
}

impl<T: ?Sized + ToOwned> Scripted<T> {
    /// The inputs, in order.
    pub fn new(items: Vec<(T::Owned, Option<u64>)>) -> Self {
        Self { items, next: 0 }
    }

    /// Start again from the first input.
    pub fn rewind(&mut self) {
        self.next = 0;
    }
}

impl<T: ?Sized + ToOwned> Source for Scripted<T> {
    type Item = T;
    fn poll(&mut self) -> Event {
        match self.items.get(self.next) {
            Some(&(_, rx_ns)) => {
                self.next += 1;
                Event::Ready { rx_ns }
            }
            None => Event::End,
        }
    }
    fn current(&self) -> &T {
        self.items[self.next.saturating_sub(1)].0.borrow()
    }
    fn is_up(&self) -> bool {
        true
    }
    fn link_errors(&self) -> u64 {
        0
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scripted_source_hands_out_its_inputs_then_ends() {
        let mut s = Scripted::<[u8]>::new(vec![(vec![1, 2], Some(5)), (vec![3], None)]);
        assert_eq!(s.poll(), Event::Ready { rx_ns: Some(5) });
        assert_eq!(s.current(), &[1, 2]);
        assert_eq!(s.poll(), Event::Ready { rx_ns: None });
        assert_eq!(s.current(), &[3]);
        assert_eq!(s.poll(), Event::End);
        s.rewind();
        assert_eq!(s.poll(), Event::Ready { rx_ns: Some(5) });
    }
}
