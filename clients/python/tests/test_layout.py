"""The ctypes mirrors have the Rust layout: size and every field offset
(the numbers are the Rust compiler's, written by the generator)."""

import ctypes
import os
import sys
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from ldvnav import messages  # noqa: E402


class Layout(unittest.TestCase):
    def test_every_message_has_the_rust_size_and_offsets(self):
        self.assertEqual(len(messages.MESSAGES), 8)
        for t in messages.MESSAGES:
            self.assertEqual(ctypes.sizeof(t), t.RUST_SIZE, t.__name__)
            self.assertEqual([f[0] for f in t._fields_], list(t.RUST_OFFSETS), t.__name__)
            for name, off in t.RUST_OFFSETS.items():
                self.assertEqual(getattr(t, name).offset, off, f"{t.__name__}.{name}")
            self.assertTrue(t.type_name().startswith("ldvnav::"))


if __name__ == "__main__":
    unittest.main()
