//! One DBC signal's decoding (docs/protocols/dbc-imu.md): its raw bits out
//! of a frame's data in Intel (`@1`, little-endian: the start bit is the
//! LSB, bits run up through the bytes) or Motorola (`@0`, big-endian: the
//! start bit is the MSB in the DBC's sawtooth numbering, bits run down
//! within a byte and on into the next byte's bit 7) order, two's
//! complement when signed (`-`), then `factor * raw + offset`; a
//! multiplexed signal only in frames whose multiplexor has its value.
use can_dbc::{ByteOrder, MultiplexIndicator, Signal, ValueType};

/// A signal, ready to decode.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalCodec {
    /// DBC start bit.
    pub start_bit: u16,
    /// Length, bits (1..=64).
    pub size: u16,
    /// Motorola (big-endian) order.
    pub big_endian: bool,
    /// Two's complement.
    pub signed: bool,
    /// Physical = factor * raw + offset.
    pub factor: f64,
    /// See `factor`.
    pub offset: f64,
}

impl SignalCodec {
    /// From the DBC's signal, or why it cannot be decoded.
    pub fn from_dbc(s: &Signal) -> Result<Self, String> {
        if s.size == 0 || s.size > 64 {
            return Err(format!("{} bits: must be 1..=64", s.size));
        }
        if s.start_bit > 511 {
            return Err(format!("start bit {} beyond a 64-byte frame", s.start_bit));
        }
        if !(s.factor.is_finite() && s.offset.is_finite()) || s.factor == 0.0 {
            return Err(format!("factor {} / offset {}", s.factor, s.offset));
        }
        Ok(Self {
            start_bit: s.start_bit as u16,
            size: s.size as u16,
            big_endian: s.byte_order == ByteOrder::BigEndian,
            signed: s.value_type == ValueType::Signed,
            factor: s.factor,
            offset: s.offset,
        })
    }

    /// The bytes a frame needs for this signal (its highest byte + 1).
    pub fn bytes_needed(&self) -> usize {
        let mut hi = 0;
        self.for_each_bit(|pos| hi = hi.max(pos / 8));
        usize::from(hi) + 1
    }

    /// Bit positions (byte * 8 + bit in byte, bit 0 the LSB), MSB first.
    fn for_each_bit(&self, mut f: impl FnMut(u16)) {
        if self.big_endian {
            let mut pos = self.start_bit;
            for _ in 0..self.size {
                f(pos);
                // Down within the byte, then on to the next byte's bit 7.
                pos = if pos.is_multiple_of(8) {
                    pos + 15
                } else {
                    pos - 1
                };
            }
        } else {
            for i in (0..self.size).rev() {
                f(self.start_bit + i);
            }
        }
    }

    /// The raw value (sign-extended when signed) from `data`; None when the
    /// frame is too short for it.
    pub fn raw(&self, data: &[u8]) -> Option<i128> {
        let mut v: u64 = 0;
        let mut short = false;
        self.for_each_bit(|pos| {
            let byte = usize::from(pos / 8);
            let bit = match data.get(byte) {
                Some(b) => (b >> (pos % 8)) & 1,
                None => {
                    short = true;
                    0
                }
            };
            v = (v << 1) | u64::from(bit);
        });
        if short {
            return None;
        }
        let n = u32::from(self.size);
        Some(if self.signed && n < 128 && (v >> (n - 1)) & 1 == 1 {
            i128::from(v) - (1i128 << n)
        } else {
            i128::from(v)
        })
    }

    /// Write `phys` into `data` (long enough: [`SignalCodec::bytes_needed`])
    /// as the DBC says, rounded to the nearest raw value; false when it had
    /// to be clamped to the signal's range.
    pub fn encode(&self, phys: f64, data: &mut [u8]) -> bool {
        let n = u32::from(self.size);
        let (lo, hi) = if self.signed {
            (-(1i128 << (n - 1)), (1i128 << (n - 1)) - 1)
        } else {
            (0, (1i128 << n) - 1)
        };
        let want = ((phys - self.offset) / self.factor).round();
        let raw = (want as i128).clamp(lo, hi);
        let bits = (raw as u128 & ((1u128 << n) - 1)) as u64;
        let mut i = n;
        self.for_each_bit(|pos| {
            i -= 1;
            let (byte, mask) = (usize::from(pos / 8), 1u8 << (pos % 8));
            if (bits >> i) & 1 == 1 {
                data[byte] |= mask;
            } else {
                data[byte] &= !mask;
            }
        });
        want.is_finite() && raw as f64 == want
    }

    /// The physical value, or None when the frame is too short.
    pub fn value(&self, data: &[u8]) -> Option<f64> {
        self.raw(data).map(|r| self.factor * r as f64 + self.offset)
    }
}

/// A signal's place in a multiplexed message: always there, or only when
/// the message's multiplexor has this value.
pub fn mux_value(s: &Signal) -> Option<u64> {
    match s.multiplexer_indicator {
        MultiplexIndicator::MultiplexedSignal(v)
        | MultiplexIndicator::MultiplexorAndMultiplexedSignal(v) => Some(v),
        MultiplexIndicator::Plain | MultiplexIndicator::Multiplexor => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sig(start_bit: u16, size: u16, big_endian: bool, signed: bool) -> SignalCodec {
        SignalCodec {
            start_bit,
            size,
            big_endian,
            signed,
            factor: 1.0,
            offset: 0.0,
        }
    }

    #[test]
    fn intel_bits_run_up_from_the_start_bit() {
        // 12 bits from bit 4: byte 0 high nibble is the LSBs, byte 1 the MSBs.
        let s = sig(4, 12, false, false);
        assert_eq!(s.raw(&[0xA0, 0xBC]), Some(0xBCA));
        assert_eq!(s.bytes_needed(), 2);
        // Signed 16 bits: 0xFFFE is -2.
        assert_eq!(sig(0, 16, false, true).raw(&[0xFE, 0xFF]), Some(-2));
    }

    #[test]
    fn motorola_bits_run_down_from_the_msb_across_bytes() {
        // DBC "7|16@0": MSB is bit 7 of byte 0, LSB bit 0 of byte 1 (big-endian u16).
        let s = sig(7, 16, true, false);
        assert_eq!(s.raw(&[0x12, 0x34]), Some(0x1234));
        assert_eq!(s.bytes_needed(), 2);
        // "3|12@0": bits 3..0 of byte 0, then all of byte 1.
        assert_eq!(sig(3, 12, true, false).raw(&[0xF5, 0x67]), Some(0x567));
        // Signed Motorola: 0x8000 is -32768.
        assert_eq!(sig(7, 16, true, true).raw(&[0x80, 0x00]), Some(-32768));
        assert_eq!(
            sig(7, 16, true, false).raw(&[0x80]),
            None,
            "frame too short"
        );
    }

    #[test]
    fn encoding_is_the_inverse_of_decoding_in_both_orders() {
        for (start, size, be, signed) in [
            (7, 16, true, true),
            (3, 12, true, false),
            (4, 21, false, true),
            (59, 4, true, false),
            (0, 64, false, true),
        ] {
            let mut s = sig(start, size, be, signed);
            s.factor = 0.25;
            s.offset = -3.0;
            for raw in [-5i128, 0, 1, 77, 2047] {
                let hi = if signed {
                    (1i128 << (size - 1)) - 1
                } else {
                    (1i128 << size) - 1
                };
                if raw > hi || (!signed && raw < 0) {
                    continue;
                }
                let mut data = [0xA5u8; 8];
                assert!(s.encode(raw as f64 * 0.25 - 3.0, &mut data));
                assert_eq!(s.raw(&data), Some(raw), "{start}|{size} be {be} raw {raw}");
            }
        }
        let s = sig(0, 8, false, true);
        let mut d = [0u8; 1];
        assert!(!s.encode(300.0, &mut d), "clamped");
        assert_eq!(s.raw(&d), Some(127));
    }

    #[test]
    fn sixty_four_bits_and_scaling() {
        let s = sig(0, 64, false, true);
        assert_eq!(s.raw(&[0xFF; 8]), Some(-1));
        let mut s = sig(0, 8, false, true);
        s.factor = 0.5;
        s.offset = 10.0;
        assert_eq!(s.value(&[0xFC]), Some(8.0)); // -4 * 0.5 + 10
    }
}
