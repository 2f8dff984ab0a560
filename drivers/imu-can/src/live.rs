//! Live SocketCAN source: an FD-capable raw socket with a read timeout and
//! all error frames accepted. A failed read (interface down, bus-off) drops
//! the socket; the next call reopens it, so the driver recovers by itself.
use crate::candump::RxFrame;
use socketcan::{CanFdSocket, Socket, SocketOptions};
use std::io;
use std::time::Duration;

/// The live source.
pub struct LiveCan {
    iface: String,
    sock: Option<CanFdSocket>,
    timeout: Duration,
    /// Read errors and failed reopen attempts.
    pub link_errors: u64,
    /// Successful reopenings after an error.
    pub reopens: u64,
}

impl LiveCan {
    /// Open `iface`; fails (e.g. EAFNOSUPPORT on a kernel without CAN, ENODEV
    /// for a missing interface) with the OS error.
    pub fn open(iface: &str, timeout: Duration) -> io::Result<Self> {
        let sock = Self::socket(iface, timeout)?;
        Ok(Self {
            iface: iface.into(),
            sock: Some(sock),
            timeout,
            link_errors: 0,
            reopens: 0,
        })
    }

    fn socket(iface: &str, timeout: Duration) -> io::Result<CanFdSocket> {
        let s = CanFdSocket::open(iface)?;
        s.set_read_timeout(timeout)?;
        s.set_error_filter_accept_all()?;
        // Kernel receive timestamps (SO_TIMESTAMPNS); wall-clock, converted below.
        let _ = s.set_recv_timestamp(true);
        Ok(s)
    }

    /// Whether the socket is open.
    pub fn is_up(&self) -> bool {
        self.sock.is_some()
    }

    /// Next frame, `Ok(None)` on timeout; `Err` once per failure (the socket
    /// is then closed and reopened by a later call). The frame's `t_us` is the
    /// kernel's receive time converted to the clock `now_us` reads (the
    /// driver passes CLOCK_MONOTONIC): `t = now_mono - (now_wall - t_kernel)`;
    /// without a kernel timestamp it is `now_us()`.
    pub fn next_frame(&mut self, now_us: impl Fn() -> u64) -> io::Result<Option<RxFrame>> {
        let sock = match &self.sock {
            Some(s) => s,
            None => match Self::socket(&self.iface, self.timeout) {
                Ok(s) => {
                    self.reopens += 1;
                    self.sock.insert(s)
                }
                Err(e) => {
                    self.link_errors += 1;
                    std::thread::sleep(self.timeout);
                    return Err(e);
                }
            },
        };
        match sock.read_frame_with_timestamp() {
            Ok((f, t_kernel)) => {
                let now = now_us();
                let age_us = std::time::SystemTime::now()
                    .duration_since(t_kernel)
                    .map_or(0, |d| d.as_micros() as u64);
                Ok(Some(RxFrame::from_any(now.saturating_sub(age_us), &f)))
            }
            Err(e)
                if matches!(
                    e.kind(),
                    io::ErrorKind::WouldBlock
                        | io::ErrorKind::TimedOut
                        | io::ErrorKind::Interrupted
                ) =>
            {
                Ok(None)
            }
            Err(e) => {
                self.link_errors += 1;
                self.sock = None;
                Err(e)
            }
        }
    }
}
