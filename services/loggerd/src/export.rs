//! Export of logs: one CSV per service (columns are the message fields,
//! arrays as `name_0, name_1, ...`), and MCAP (json message encoding with a
//! JSON schema per channel, lz4 chunks) that opens in Foxglove, with the
//! positions and the pose also in Foxglove's well-known schemas and the
//! plot channels of [`ldvnav_views`] for its Map, 3D and Plot panels. MCAP log
//! times are wall-clock: `start_unix_ns + (t_ns - start_mono_ns)` from the
//! log header; messages without a publication time get the header start.
use ldvnav_log::{Header, Record, SERVICES};
use serde_json::Value;
use std::borrow::Cow;
use std::collections::BTreeMap;
use std::io::Write;
use std::path::Path;
use std::sync::Arc;
use thiserror::Error;

/// Errors of the exporter.
#[derive(Debug, Error)]
pub enum ExportError {
    /// I/O on a named file.
    #[error("{0}: {1}")]
    Io(String, std::io::Error),
    /// MCAP writing.
    #[error("MCAP: {0}")]
    Mcap(String),
}

/// (service index, the message as JSON, its `t_ns`) of a message record.
pub fn as_json(r: &Record) -> Option<(usize, Value, u64)> {
    let v = match r {
        Record::Imu(m) => serde_json::to_value(m),
        Record::Ldv(m) => serde_json::to_value(m),
        Record::DriverStatus(m) => serde_json::to_value(m),
        Record::Velocity(m) => serde_json::to_value(m),
        Record::Nav(m) => serde_json::to_value(m),
        Record::Calibration(m) => serde_json::to_value(m),
        Record::FusionStatus(m) => serde_json::to_value(m),
        Record::Dr(m) => serde_json::to_value(m),
        Record::Lost { .. } => return None,
    }
    .ok()?;
    let t = v.get("t_ns").and_then(Value::as_u64).unwrap_or(0);
    Some((r.service()?, v, t))
}

/// Flatten a message object into (column, value) pairs.
pub fn flatten(v: &Value) -> Vec<(String, String)> {
    let mut out = Vec::new();
    if let Value::Object(m) = v {
        for (k, x) in m {
            match x {
                Value::Array(a) => {
                    for (i, e) in a.iter().enumerate() {
                        out.push((format!("{k}_{i}"), scalar(e)));
                    }
                }
                e => out.push((k.clone(), scalar(e))),
            }
        }
    }
    out
}

fn scalar(v: &Value) -> String {
    match v {
        // serde_json writes NaN as null: keep it a number column.
        Value::Null => "NaN".into(),
        Value::String(s) => s.clone(),
        x => x.to_string(),
    }
}

/// Write `<dir>/<service>.csv` for every service present (and `lost.csv`).
pub fn to_csv(records: &[Record], dir: &Path) -> Result<[u64; 8], ExportError> {
    std::fs::create_dir_all(dir).map_err(|e| ExportError::Io(dir.display().to_string(), e))?;
    let mut files: BTreeMap<usize, std::io::BufWriter<std::fs::File>> = BTreeMap::new();
    let mut counts = [0u64; 8];
    let mut lost = Vec::new();
    for r in records {
        if let Record::Lost { service, count } = r {
            lost.push((*service, *count));
            continue;
        }
        let Some((s, v, _)) = as_json(r) else {
            continue;
        };
        let cols = flatten(&v);
        let path = dir.join(format!("{}.csv", SERVICES[s]));
        let io = |e| ExportError::Io(path.display().to_string(), e);
        let w = match files.entry(s) {
            std::collections::btree_map::Entry::Occupied(e) => e.into_mut(),
            std::collections::btree_map::Entry::Vacant(e) => {
                let f = std::fs::File::create(&path).map_err(io)?;
                let mut w = std::io::BufWriter::new(f);
                let head: Vec<&str> = cols.iter().map(|c| c.0.as_str()).collect();
                writeln!(w, "{}", head.join(",")).map_err(io)?;
                e.insert(w)
            }
        };
        let row: Vec<&str> = cols.iter().map(|c| c.1.as_str()).collect();
        writeln!(w, "{}", row.join(",")).map_err(io)?;
        counts[s] += 1;
    }
    for (s, mut w) in files {
        w.flush()
            .map_err(|e| ExportError::Io(SERVICES[s].to_string(), e))?;
    }
    let path = dir.join("lost.csv");
    let mut text = String::from("service,count\n");
    for (s, c) in lost {
        let name = SERVICES.get(usize::from(s)).copied().unwrap_or("unknown");
        text += &format!("{name},{c}\n");
    }
    std::fs::write(&path, text).map_err(|e| ExportError::Io(path.display().to_string(), e))?;
    Ok(counts)
}

fn json_schema(name: &str, v: &Value) -> Vec<u8> {
    serde_json::to_vec(&ldvnav_views::schema_of(name, v)).unwrap_or_default()
}

/// Messages an MCAP export wrote.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct McapCounts {
    /// Per service, [`SERVICES`] order.
    pub services: [u64; 8],
    /// Per view channel, [`ldvnav_views::channels`] order.
    pub views: [u64; ldvnav_views::N_CHANNELS],
}

/// Write an MCAP file of every message record, and beside them the
/// view channels of [`ldvnav_views`] at most `geo_rate_hz` each (0: none).
pub fn to_mcap(
    records: &[Record],
    header: &Header,
    path: &Path,
    geo_rate_hz: f64,
) -> Result<McapCounts, ExportError> {
    let m = |e: mcap::McapError| ExportError::Mcap(e.to_string());
    let f =
        std::fs::File::create(path).map_err(|e| ExportError::Io(path.display().to_string(), e))?;
    let mut w = mcap::WriteOptions::new()
        .compression(Some(mcap::Compression::Lz4))
        .profile("")
        .create(std::io::BufWriter::new(f))
        .map_err(m)?;
    let type_names = [
        "ldvnav.ImuSample",
        "ldvnav.LdvSample",
        "ldvnav.DriverStatus",
        "ldvnav.VelocityMsg",
        "ldvnav.NavStateMsg",
        "ldvnav.CalibrationMsg",
        "ldvnav.FusionStatus",
        "ldvnav.DrMsg",
    ];
    let mut channels: [Option<u16>; 8] = [None; 8];
    let mut view_channels: [Option<u16>; ldvnav_views::N_CHANNELS] =
        [None; ldvnav_views::N_CHANNELS];
    let mut views = (geo_rate_hz > 0.0).then(|| ldvnav_views::Views::new(geo_rate_hz));
    let mut n = McapCounts::default();
    let channel = |w: &mut mcap::Writer<_>, topic: String, schema: &str, data: Vec<u8>| {
        let ch = mcap::Channel {
            topic,
            schema: Some(Arc::new(mcap::Schema {
                name: schema.into(),
                encoding: "jsonschema".into(),
                data: Cow::Owned(data),
            })),
            message_encoding: "json".into(),
            metadata: BTreeMap::new(),
        };
        w.add_channel(&ch).map_err(m)
    };
    for r in records {
        let Some((s, v, t_ns)) = as_json(r) else {
            continue;
        };
        let id = match channels[s] {
            Some(id) => id,
            None => {
                let schema = json_schema(type_names[s], &v);
                let id = channel(
                    &mut w,
                    format!("/ldvnav/{}", SERVICES[s]),
                    type_names[s],
                    schema,
                )?;
                *channels[s].insert(id)
            }
        };
        let wall = if t_ns >= header.start_mono_ns {
            header.start_unix_ns + (t_ns - header.start_mono_ns)
        } else {
            header
                .start_unix_ns
                .saturating_sub(header.start_mono_ns - t_ns)
        };
        let data = serde_json::to_vec(&v).unwrap_or_default();
        let head = |channel_id, sequence: u64| mcap::records::MessageHeader {
            channel_id,
            sequence: sequence as u32,
            log_time: wall,
            publish_time: wall,
        };
        w.write_to_known_channel(&head(id, n.services[s]), &data)
            .map_err(m)?;
        n.services[s] += 1;
        for (c, msg) in views.as_mut().map(|g| g.push(r, wall)).unwrap_or_default() {
            let id = match view_channels[c] {
                Some(id) => id,
                None => {
                    let ch = ldvnav_views::channels()[c];
                    let schema =
                        serde_json::to_vec(&ldvnav_views::channel_schema(c)).unwrap_or_default();
                    *view_channels[c].insert(channel(&mut w, ch.topic.into(), ch.schema, schema)?)
                }
            };
            let data = serde_json::to_vec(&msg).unwrap_or_default();
            w.write_to_known_channel(&head(id, n.views[c]), &data)
                .map_err(m)?;
            n.views[c] += 1;
        }
    }
    w.finish().map_err(m)?;
    Ok(n)
}
