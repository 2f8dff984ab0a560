//! Serial capture files (docs/protocols/ldv-serial.md, "Capture files"):
//! the 8-byte magic `LDVCAP1\n`, then records `t_ns: u64 LE | len: u16 LE |
//! len bytes` — raw bytes as read from the port with their reception time.
use std::io::{self, Read, Write};

/// File magic.
pub const MAGIC: &[u8; 8] = b"LDVCAP1\n";

/// Writes a capture.
pub struct CaptureWriter<W: Write> {
    w: W,
}

impl<W: Write> CaptureWriter<W> {
    /// Start a capture (writes the magic).
    pub fn new(mut w: W) -> io::Result<Self> {
        w.write_all(MAGIC)?;
        Ok(Self { w })
    }

    /// Append one chunk of bytes received at `t_ns`.
    pub fn chunk(&mut self, t_ns: u64, bytes: &[u8]) -> io::Result<()> {
        for part in bytes.chunks(u16::MAX as usize) {
            self.w.write_all(&t_ns.to_le_bytes())?;
            self.w.write_all(&(part.len() as u16).to_le_bytes())?;
            self.w.write_all(part)?;
        }
        Ok(())
    }

    /// Finish.
    pub fn finish(mut self) -> io::Result<W> {
        self.w.flush()?;
        Ok(self.w)
    }
}

/// Reads a capture, chunk by chunk. A file cut off mid-record ends cleanly
/// at the last whole record (reported by [`CaptureReader::truncated`]).
pub struct CaptureReader<R: Read> {
    r: R,
    buf: Vec<u8>,
    truncated: bool,
}

impl<R: Read> CaptureReader<R> {
    /// Open; fails if the magic is wrong.
    pub fn new(mut r: R) -> io::Result<Self> {
        let mut m = [0u8; 8];
        r.read_exact(&mut m)?;
        if &m != MAGIC {
            return Err(io::Error::new(
                io::ErrorKind::InvalidData,
                "not an ldv-nav serial capture (bad magic)",
            ));
        }
        Ok(Self {
            r,
            buf: Vec::with_capacity(4096),
            truncated: false,
        })
    }

    /// Next chunk `(t_ns, bytes)`, or `None` at the end.
    pub fn next_chunk(&mut self) -> io::Result<Option<(u64, &[u8])>> {
        let mut h = [0u8; 10];
        match read_full(&mut self.r, &mut h)? {
            0 => return Ok(None),
            10 => {}
            _ => {
                self.truncated = true;
                return Ok(None);
            }
        }
        let t = u64::from_le_bytes(h[..8].try_into().expect("8 bytes"));
        let n = usize::from(u16::from_le_bytes([h[8], h[9]]));
        self.buf.resize(n, 0);
        if read_full(&mut self.r, &mut self.buf)? != n {
            self.truncated = true;
            return Ok(None);
        }
        Ok(Some((t, &self.buf)))
    }

    /// Whether the file ended inside a record.
    pub fn truncated(&self) -> bool {
        self.truncated
    }
}

fn read_full(r: &mut impl Read, buf: &mut [u8]) -> io::Result<usize> {
    let mut got = 0;
    while got < buf.len() {
        match r.read(&mut buf[got..]) {
            Ok(0) => break,
            Ok(k) => got += k,
            Err(e) if e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) => return Err(e),
        }
    }
    Ok(got)
}
