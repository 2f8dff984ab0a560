//! The bridge's public port (docs/services.md, "Foxglove"): each viewer's
//! connection is relayed to the SDK's WebSocket server on a loopback port,
//! its HTTP upgrade head rewritten by [`ldvnav_foxglove::subprotocol`] when
//! the viewer offers only the protocol's old name, every byte after it
//! passed through untouched.
use ldvnav_foxglove::subprotocol::{head_len, rewrite_request, rewrite_response, MAX_HEAD};
use std::io::{Error, ErrorKind, Result};
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::{TcpListener, TcpStream};

/// Accept viewers on `listener` for ever, each relayed to `127.0.0.1:sdk_port`.
pub async fn serve(listener: TcpListener, sdk_port: u16) {
    loop {
        match listener.accept().await {
            Ok((sock, peer)) => {
                tokio::spawn(async move {
                    if let Err(e) = relay(sock, sdk_port).await {
                        tracing::warn!("viewer {peer}: {e}");
                    }
                });
            }
            // Out of file descriptors and the like: not a reason to stop serving.
            Err(e) => {
                tracing::warn!("accepting a viewer: {e}");
                tokio::time::sleep(std::time::Duration::from_millis(100)).await;
            }
        }
    }
}

/// The HTTP head at the start of `s` and what came after it.
async fn read_head(s: &mut TcpStream) -> Result<(Vec<u8>, Vec<u8>)> {
    let mut buf = Vec::with_capacity(1024);
    let mut chunk = [0u8; 1024];
    loop {
        let n = s.read(&mut chunk).await?;
        if n == 0 {
            return Err(Error::new(
                ErrorKind::UnexpectedEof,
                "closed before its HTTP head",
            ));
        }
        buf.extend_from_slice(&chunk[..n]);
        if let Some(h) = head_len(&buf) {
            let rest = buf.split_off(h);
            return Ok((buf, rest));
        }
        if buf.len() > MAX_HEAD {
            return Err(Error::new(ErrorKind::InvalidData, "HTTP head too long"));
        }
    }
}

async fn relay(mut viewer: TcpStream, sdk_port: u16) -> Result<()> {
    let (head, rest) = read_head(&mut viewer).await?;
    let (head, rename) = match std::str::from_utf8(&head) {
        Ok(h) => {
            let (h, rename) = rewrite_request(h);
            (h.into_bytes(), rename)
        }
        Err(_) => (head, false),
    };
    let mut sdk = TcpStream::connect(("127.0.0.1", sdk_port)).await?;
    sdk.set_nodelay(true)?;
    viewer.set_nodelay(true)?;
    sdk.write_all(&head).await?;
    sdk.write_all(&rest).await?;
    if rename {
        let (res, rest) = read_head(&mut sdk).await?;
        let res = String::from_utf8_lossy(&res);
        viewer.write_all(rewrite_response(&res).as_bytes()).await?;
        viewer.write_all(&rest).await?;
    }
    tokio::io::copy_bidirectional(&mut viewer, &mut sdk).await?;
    Ok(())
}
