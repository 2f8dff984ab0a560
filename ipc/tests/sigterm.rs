//! A service process that has made its node survives a SIGTERM and sees it
//! at its next wait, even if it has never waited before (iceoryx2 installs
//! its handler lazily; `ldvnav_ipc::service_node` installs it at once). Its
//! own test binary: signal dispositions are process-wide. Without the
//! handler the raise kills this test process, and the test run fails.
use iceoryx2::node::NodeWaitFailure;
use ldvnav_ipc::{service_node, IpcSettings};
use nix::sys::signal::{raise, Signal};
use std::time::Duration;

#[test]
fn sigterm_after_node_creation_is_a_termination_request() {
    let n = service_node(&IpcSettings {
        node_name: "sigterm-test".into(),
        prefix: format!("ldvt_sigterm_{}_", std::process::id()),
        root: None,
        backpressure: false,
        buffer: ldvnav_ipc::SUBSCRIBER_BUFFER,
    })
    .unwrap();
    raise(Signal::SIGTERM).unwrap();
    assert!(matches!(
        n.wait(Duration::ZERO),
        Err(NodeWaitFailure::TerminationRequest)
    ));
    // Consumed: the next wait goes on.
    assert!(n.wait(Duration::ZERO).is_ok());
}
