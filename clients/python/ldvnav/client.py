"""A node on the system's iceoryx2 prefix and typed subscribers with the
system's QoS that count lost messages by their sequence numbers, as
`ldvnav-client` does in Rust (docs/messages.md, "QoS").

The settings come from the same environment the processes read:
`LDVNAV_IPC_PREFIX` (default `iox2_`), `LDVNAV_IPC_ROOT` and
`LDVNAV_IPC_BUFFER` (samples each subscriber's buffer holds, default 400).
"""

import ctypes
import os

import iceoryx2 as iox2

#: Default subscriber buffer, samples (2 s of 200 Hz data), as `ldvnav_ipc::SUBSCRIBER_BUFFER`.
SUBSCRIBER_BUFFER = 400
#: The system's QoS (`ldvnav_ipc::open_pubsub`): every port must open the service with it.
MAX_SUBSCRIBERS = 16
MAX_PUBLISHERS = 2


def _buffer(buffer):
    if buffer is not None:
        return int(buffer)
    return int(os.environ.get("LDVNAV_IPC_BUFFER", SUBSCRIBER_BUFFER))


def connect(name="python-client", prefix=None, root=None):
    """A node of the system on `prefix` (default `$LDVNAV_IPC_PREFIX` or `iox2_`)."""
    cfg = iox2.config.default()
    prefix = prefix or os.environ.get("LDVNAV_IPC_PREFIX")
    if prefix:
        cfg.global_cfg.prefix = iox2.FileName.new(prefix)
    root = root or os.environ.get("LDVNAV_IPC_ROOT")
    if root:
        cfg.global_cfg.root_path = iox2.Path.new(root)
    return iox2.NodeBuilder.new().name(iox2.NodeName.new(name)).config(cfg).create(iox2.ServiceType.Ipc)


class Subscription:
    """A subscriber of one message type; `received` and `lost` count by `seq`
    (a publisher restart, numbers going back, is counted in `restarts`)."""

    def __init__(self, node, msg_type, buffer=None):
        n = _buffer(buffer)
        service = (
            node.service_builder(iox2.ServiceName.new(msg_type.SERVICE))
            .publish_subscribe(msg_type)
            .subscriber_max_buffer_size(n)
            .history_size(0)
            .max_subscribers(MAX_SUBSCRIBERS)
            .max_publishers(MAX_PUBLISHERS)
            .open_or_create()
        )
        self.msg_type = msg_type
        self._sub = service.subscriber_builder().buffer_size(n).create()
        self._last = None
        self.received = 0
        self.lost = 0
        self.restarts = 0

    def receive(self):
        """The next message (a copy), or None if there is none now."""
        sample = self._sub.receive()
        if sample is None:
            return None
        m = self.msg_type()
        ctypes.pointer(m)[0] = sample.payload().contents
        del sample  # returns the loan to the publisher
        if self._last is not None:
            if m.seq > self._last + 1:
                self.lost += m.seq - self._last - 1
            elif m.seq <= self._last:
                self.restarts += 1
        self._last = m.seq
        self.received += 1
        return m

    def drain(self):
        """Every message available now."""
        out = []
        while (m := self.receive()) is not None:
            out.append(m)
        return out


def subscribe(node, msg_type, buffer=None):
    """A :class:`Subscription` of `msg_type` (a class of `ldvnav.messages`)."""
    return Subscription(node, msg_type, buffer)
