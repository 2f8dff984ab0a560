//! The inverse of [`super::DbcImuCodec`]: `ImuSample`s as the frames a
//! vendor IMU of the mapping would send (each mapped message, one frame per
//! multiplexor value it carries, `complete_on` last), for replaying a
//! simulated drive through the DBC path (`ldvnav encode-imu --dbc-map`).
use super::DbcImuCodec;
use ldvnav_types::ImuSample;

/// One frame: identifier and data.
pub type Frame = (u32, Vec<u8>);

impl DbcImuCodec {
    /// The frames of `s` with sample counter `counter` and device time
    /// `t_us`, or the axes whose value did not fit its signal (clamped).
    pub fn encode(&self, s: &ImuSample, counter: u64, t_us: u64) -> (Vec<Frame>, Vec<usize>) {
        let k = [
            if self.rate[0] { self.dt_s } else { 1.0 },
            if self.rate[1] { self.dt_s } else { 1.0 },
        ];
        let phys: [f64; 6] = std::array::from_fn(|i| {
            let v = if i < 3 {
                s.d_theta_rad[i]
            } else {
                s.d_v_mps[i - 3]
            };
            v / (self.axes[i].scale * k[i / 3])
        });
        let mut order: Vec<usize> = (0..self.msgs.len())
            .filter(|&m| m != self.complete_on)
            .collect();
        order.push(self.complete_on);
        let (mut frames, mut clamped) = (Vec::new(), Vec::new());
        for m in order {
            let msg = &self.msgs[m];
            let mut muxes: Vec<Option<u64>> = self
                .axes
                .iter()
                .chain(self.counter.iter().map(|c| &c.0))
                .chain(self.time.iter())
                .filter(|b| b.msg == m)
                .map(|b| b.mux)
                .collect();
            muxes.sort();
            muxes.dedup();
            for mux in muxes {
                let mut data = vec![0u8; msg.needed];
                if let (Some(mx), Some(v)) = (msg.multiplexor, mux) {
                    mx.encode(v as f64 * mx.factor + mx.offset, &mut data);
                }
                for (i, b) in self.axes.iter().enumerate() {
                    if b.msg == m && b.mux == mux && !b.codec.encode(phys[i], &mut data) {
                        clamped.push(i);
                    }
                }
                if let Some((b, _)) = self
                    .counter
                    .as_ref()
                    .filter(|c| c.0.msg == m && c.0.mux == mux)
                {
                    let modulo = 2f64.powi(i32::from(b.codec.size));
                    b.codec.encode(
                        (counter as f64) % modulo * b.codec.factor + b.codec.offset,
                        &mut data,
                    );
                }
                if let Some(b) = self.time.as_ref().filter(|b| b.msg == m && b.mux == mux) {
                    b.codec
                        .encode((t_us % (1 << 32)) as f64 / b.scale, &mut data);
                }
                frames.push((msg.id, data));
            }
        }
        (frames, clamped)
    }
}
