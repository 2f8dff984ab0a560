//! Both names of the protocol (docs/services.md, "Foxglove"): the Foxglove
//! WebSocket protocol v1 was `foxglove.websocket.v1` (ws-protocol, the npm
//! `@foxglove/ws-protocol` client, older Foxglove Studio, Lichtblick,
//! PlotJuggler) and is `foxglove.sdk.v1` in the Foxglove SDK, with the same
//! messages; the SDK's server accepts only the new name. The bridge's
//! public port therefore reads each connection's HTTP upgrade request, and
//! when the client offers only the old name, offers the new one to the SDK
//! server (on a loopback port of its own) and names the old one in the
//! response, then passes the bytes through untouched. These are the two
//! header rewrites; `main.rs` does the plumbing.

/// The SDK's name of the protocol.
pub const SDK_V1: &str = "foxglove.sdk.v1";
/// The protocol's original name.
pub const WEBSOCKET_V1: &str = "foxglove.websocket.v1";
/// Longest request or response head read before giving up on a connection.
pub const MAX_HEAD: usize = 16 * 1024;

const HEADER: &str = "sec-websocket-protocol";

/// The length of the HTTP head at the start of `buf` (through the blank
/// line), once it is all there.
pub fn head_len(buf: &[u8]) -> Option<usize> {
    buf.windows(4).position(|w| w == b"\r\n\r\n").map(|i| i + 4)
}

/// The subprotocols a request head offers.
fn offered(head: &str) -> Vec<&str> {
    head.split("\r\n")
        .filter_map(|l| l.split_once(':'))
        .filter(|(k, _)| k.trim().eq_ignore_ascii_case(HEADER))
        .flat_map(|(_, v)| v.split(','))
        .map(str::trim)
        .collect()
}

/// The request head to send to the SDK server, and whether the response
/// must name the old protocol: unchanged unless the client offers the old
/// name and no name the SDK knows.
pub fn rewrite_request(head: &str) -> (String, bool) {
    let o = offered(head);
    if o.iter().any(|p| p.starts_with(SDK_V1)) || !o.contains(&WEBSOCKET_V1) {
        return (head.to_string(), false);
    }
    let lines: Vec<String> = head
        .split("\r\n")
        .map(|l| match l.split_once(':') {
            Some((k, _)) if k.trim().eq_ignore_ascii_case(HEADER) => format!("{k}: {SDK_V1}"),
            _ => l.to_string(),
        })
        .collect();
    (lines.join("\r\n"), true)
}

/// The SDK server's response head with the protocol it chose named by the
/// old name the client asked for.
pub fn rewrite_response(head: &str) -> String {
    head.split("\r\n")
        .map(|l| match l.split_once(':') {
            Some((k, v)) if k.trim().eq_ignore_ascii_case(HEADER) && v.trim() == SDK_V1 => {
                format!("{k}: {WEBSOCKET_V1}")
            }
            _ => l.to_string(),
        })
        .collect::<Vec<_>>()
        .join("\r\n")
}

#[cfg(test)]
mod tests {
    use super::*;

    const OLD: &str = "GET / HTTP/1.1\r\nHost: x\r\nUpgrade: websocket\r\n\
        Sec-WebSocket-Key: abc\r\nSec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n";

    #[test]
    fn an_old_client_is_offered_to_the_sdk_by_the_new_name_and_answered_by_the_old() {
        let (req, rename) = rewrite_request(OLD);
        assert!(rename);
        assert!(
            req.contains("Sec-WebSocket-Protocol: foxglove.sdk.v1\r\n"),
            "{req}"
        );
        assert!(req.contains("Sec-WebSocket-Key: abc\r\n") && req.ends_with("\r\n\r\n"));
        assert_eq!(head_len(req.as_bytes()), Some(req.len()));
        let res = "HTTP/1.1 101 Switching Protocols\r\nsec-websocket-protocol: foxglove.sdk.v1\r\n\
            sec-websocket-accept: xyz\r\n\r\n";
        let out = rewrite_response(res);
        assert!(
            out.contains("sec-websocket-protocol: foxglove.websocket.v1\r\n"),
            "{out}"
        );
        assert!(out.contains("sec-websocket-accept: xyz\r\n") && out.ends_with("\r\n\r\n"));
    }

    #[test]
    fn a_client_that_knows_the_new_name_or_neither_passes_unchanged() {
        for h in [
            OLD.replace(
                "foxglove.websocket.v1",
                "foxglove.websocket.v1, foxglove.sdk.v1",
            ),
            OLD.replace("foxglove.websocket.v1", "foxglove.sdk.v1.1"),
            OLD.replace("foxglove.websocket.v1", "other.v1"),
            OLD.replace("Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n", ""),
        ] {
            assert_eq!(rewrite_request(&h), (h.clone(), false), "{h}");
        }
        assert_eq!(head_len(b"GET / HTTP/1.1\r\nHost"), None);
    }
}
