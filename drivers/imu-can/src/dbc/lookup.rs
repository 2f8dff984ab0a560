//! Finding what a mapping names in a DBC (docs/protocols/dbc-imu.md): the
//! file read and parsed, a message by name, a signal of it that can be
//! decoded and fits the message; each failure names the mapping's field.
use super::signal::SignalCodec;
use can_dbc::{Dbc, Message};
use driver_common::BadField;

/// The DBC text parsed, or the `dbc` field's error.
pub fn parse_dbc(text: &str) -> Result<Dbc, BadField> {
    Dbc::try_from(text).map_err(|e| BadField {
        field: "dbc",
        reason: format!("not a DBC: {e:?}"),
    })
}

/// A DBC file's text: UTF-8, or (DBC files are often Windows-1252) its
/// bytes as Latin-1 (names are ASCII; comments may not be).
pub fn read_dbc_text(path: &std::path::Path) -> std::io::Result<String> {
    let bytes = std::fs::read(path)?;
    Ok(String::from_utf8(bytes)
        .unwrap_or_else(|e| e.into_bytes().iter().map(|&b| char::from(b)).collect()))
}

/// Signal `sig` of message `msg` in `dbc`, decodable and inside its
/// message, or the mapping's `field` with what is wrong.
pub fn find_signal<'a>(
    dbc: &'a Dbc,
    msg: &str,
    sig: &str,
    field: &'static str,
) -> Result<(&'a Message, &'a can_dbc::Signal, SignalCodec), BadField> {
    let m = find_msg(dbc, msg, field)?;
    let s = m
        .signals
        .iter()
        .find(|s| s.name == sig)
        .ok_or_else(|| BadField {
            field,
            reason: format!(
                "no signal '{sig}' in message {msg} (it has: {})",
                m.signals
                    .iter()
                    .map(|s| s.name.as_str())
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
        })?;
    let codec = SignalCodec::from_dbc(s).map_err(|r| BadField {
        field,
        reason: format!("signal {sig}: {r}"),
    })?;
    if codec.bytes_needed() > m.size as usize {
        return Err(BadField {
            field,
            reason: format!("signal {sig} does not fit message {msg}'s {} bytes", m.size),
        });
    }
    Ok((m, s, codec))
}

/// Message `name` of `dbc`, or the mapping's `field` that names it.
pub fn find_msg<'a>(
    dbc: &'a Dbc,
    name: &str,
    field: &'static str,
) -> Result<&'a Message, BadField> {
    dbc.messages
        .iter()
        .find(|m| m.name == name)
        .ok_or_else(|| BadField {
            field,
            reason: format!("no message '{name}' in the DBC"),
        })
}

/// The multiplexor signal of message `m`, decodable, if it has one.
pub fn multiplexor_of(m: &Message) -> Option<Result<SignalCodec, String>> {
    m.signals
        .iter()
        .find(|s| s.multiplexer_indicator == can_dbc::MultiplexIndicator::Multiplexor)
        .map(SignalCodec::from_dbc)
}
