//! Removing what a system left under its iceoryx2 prefix once its last node
//! is gone. A node cleans its own resources when it is dropped, but the
//! prefix's global management segment (`/dev/shm/<prefix>…global_mgmt`)
//! stays for good; a demo or a test run with a prefix of its own would leave
//! one behind every time.
use crate::{ipc_config, IpcError, IpcSettings};
use iceoryx2::node::NodeState;
use iceoryx2::prelude::*;
use std::path::Path;

/// iceoryx2's own default prefix, shared with other iceoryx2 applications:
/// never cleaned here.
pub const SHARED_PREFIX: &str = "iox2_";

/// What [`remove_leftovers`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Leftovers {
    /// Nodes still alive under the prefix (then nothing is removed).
    pub alive: usize,
    /// Dead nodes whose stale resources were removed.
    pub dead_cleaned: usize,
    /// Files removed from the shared-memory directory.
    pub files_removed: usize,
}

/// Once no node of `s`'s prefix is alive: remove the stale resources of its
/// dead nodes and its global management segment. Does nothing for the
/// shared default prefix or a prefix not ending in `_` (another prefix could
/// then start with it).
pub fn remove_leftovers(s: &IpcSettings) -> Result<Leftovers, IpcError> {
    remove_leftovers_in(s, Path::new("/dev/shm"))
}

fn remove_leftovers_in(s: &IpcSettings, shm: &Path) -> Result<Leftovers, IpcError> {
    let mut out = Leftovers::default();
    if s.prefix == SHARED_PREFIX || !s.prefix.ends_with('_') {
        return Ok(out);
    }
    let config = ipc_config(s)?;
    let mut dead = Vec::new();
    Node::<ipc::Service>::list(&config, |state| {
        match state {
            NodeState::Alive(_) => out.alive += 1,
            NodeState::Dead(v) => dead.push(v),
            _ => {}
        }
        CallbackProgression::Continue
    })
    .map_err(|e| IpcError::Node("list".into(), format!("{e:?}")))?;
    if out.alive > 0 {
        return Ok(out);
    }
    for v in dead {
        if v.try_remove_stale_resources().is_ok() {
            out.dead_cleaned += 1;
        }
    }
    let Ok(dir) = std::fs::read_dir(shm) else {
        return Ok(out);
    };
    for e in dir.flatten() {
        let name = e.file_name();
        let name = name.to_string_lossy();
        if name.starts_with(&s.prefix)
            && name.ends_with(".global_mgmt")
            && std::fs::remove_file(e.path()).is_ok()
        {
            out.files_removed += 1;
        }
    }
    Ok(out)
}
