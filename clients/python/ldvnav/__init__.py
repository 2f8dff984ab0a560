"""ldv-nav's Python client: subscribe to the system's messages over iceoryx2.

`messages` holds the ctypes mirrors (generated from the Rust layout),
`client` the node and the loss-counting subscriber (docs/messages.md).
"""

from .client import SUBSCRIBER_BUFFER, Subscription, connect, subscribe
from .messages import MESSAGES, SCHEMA_VERSION

__all__ = ["MESSAGES", "SCHEMA_VERSION", "SUBSCRIBER_BUFFER", "Subscription", "connect", "subscribe"]
