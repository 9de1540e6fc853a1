//! Deterministic random numbers and the camera's sensor model: shot noise (Poisson), read noise
//! (Gaussian), full-well saturation, ADC quantisation and clipping.
//!
//! Every pixel row draws from its own generator seeded from (seed, frame, row, channel), so a
//! frame is the same for a given seed whatever the thread count or the order rows are computed.

/// SplitMix64 (Steele, Lea & Flood 2014): a seed mixer and a small generator.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    pub fn new(seed: u64) -> Self {
        SplitMix64(seed)
    }

    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
}

/// xoshiro256++ (Blackman & Vigna 2018), seeded through SplitMix64.
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
    /// A spare standard normal from the polar method.
    spare: Option<f64>,
    /// PTRS constants of the last Poisson mean (neighbouring pixels of a clear background
    /// share it).
    ptrs: Option<Ptrs>,
}

/// The constants of Hörmann's PTRS for one mean μ ≥ 10.
#[derive(Debug, Clone, Copy)]
struct Ptrs {
    mu: f64,
    a: f64,
    b: f64,
    vr: f64,
    log_mu: f64,
    ln_inv_alpha: f64,
}

impl Ptrs {
    fn new(mu: f64) -> Self {
        let b = 0.931 + 2.53 * mu.sqrt();
        Ptrs {
            mu,
            a: -0.059 + 0.02483 * b,
            b,
            vr: 0.9277 - 3.6224 / (b - 2.0),
            log_mu: mu.ln(),
            ln_inv_alpha: (1.1239 + 1.1328 / (b - 3.4)).ln(),
        }
    }
}

impl Rng {
    /// A generator for one stream: `keys` (seed, frame, row, …) are mixed into its state.
    pub fn from_keys(keys: &[u64]) -> Self {
        let mut mix = SplitMix64::new(0x6A09_E667_F3BC_C909);
        let mut h = 0u64;
        for &k in keys {
            let mut m = SplitMix64::new(h ^ k.wrapping_mul(0x9E37_79B9_7F4A_7C15));
            h = m.next_u64() ^ mix.next_u64();
        }
        let mut sm = SplitMix64::new(h);
        Rng {
            s: [sm.next_u64(), sm.next_u64(), sm.next_u64(), sm.next_u64()],
            spare: None,
            ptrs: None,
        }
    }

    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[0].wrapping_add(s[3]).rotate_left(23).wrapping_add(s[0]);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1) with 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Standard normal by Marsaglia's polar method.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let f = (-2.0 * s.ln() / s).sqrt();
                self.spare = Some(v * f);
                return u * f;
            }
        }
    }

    /// A Poisson variate of mean `mu` ≥ 0: multiplication of uniforms (Knuth) below 10, PTRS
    /// transformed rejection with squeeze above (Hörmann 1993, Insurance: Math. Econ. 12, 39).
    pub fn poisson(&mut self, mu: f64) -> f64 {
        if mu.is_nan() || mu <= 0.0 {
            return 0.0;
        }
        if mu < 10.0 {
            let limit = (-mu).exp();
            let mut k = 0.0;
            let mut prod = self.uniform();
            while prod > limit {
                k += 1.0;
                prod *= self.uniform();
            }
            return k;
        }
        let c = match self.ptrs {
            Some(c) if c.mu == mu => c,
            _ => {
                let c = Ptrs::new(mu);
                self.ptrs = Some(c);
                c
            }
        };
        let Ptrs {
            a,
            b,
            vr,
            log_mu,
            ln_inv_alpha,
            ..
        } = c;
        loop {
            let u = self.uniform() - 0.5;
            let v = self.uniform();
            let us = 0.5 - u.abs();
            let k = ((2.0 * a / us + b) * u + mu + 0.43).floor();
            if us >= 0.07 && v <= vr {
                return k;
            }
            if k < 0.0 || (us < 0.013 && v > us) {
                continue;
            }
            if v.ln() + ln_inv_alpha - (a / (us * us) + b).ln()
                <= -mu + k * log_mu - ln_factorial(k)
            {
                return k;
            }
        }
    }
}

/// ln k! for integer-valued k ≥ 0: exact sum below 16, Stirling's series above (error < 1e-12).
pub fn ln_factorial(k: f64) -> f64 {
    if k < 16.0 {
        let mut s = 0.0;
        let mut i = 2.0;
        while i <= k {
            s += f64::ln(i);
            i += 1.0;
        }
        return s;
    }
    let n = k + 1.0; // ln Γ(n)
    let inv = 1.0 / n;
    let inv2 = inv * inv;
    (n - 0.5) * n.ln() - n
        + 0.5 * (2.0 * std::f64::consts::PI).ln()
        + inv * (1.0 / 12.0 - inv2 * (1.0 / 360.0 - inv2 * (1.0 / 1260.0 - inv2 / 1680.0)))
}

/// Mean signal (electrons) from which shot noise is drawn as a normal instead of a Poisson
/// variate.
pub const GAUSSIAN_SHOT_E: f64 = 1000.0;

/// The sensor: electrons → counts.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SensorModel {
    /// Full-well capacity, electrons: the charge at which a pixel saturates.
    pub full_well_e: f64,
    /// Read noise, electrons rms (Gaussian).
    pub read_noise_e: f64,
    /// ADC resolution, bits (8…16); the ADC's full scale is the full well.
    pub adc_bits: u32,
    /// Black level added before quantisation, ADC counts.
    pub black_level: f64,
    /// Shot noise on (Poisson); off gives the noise-free expected signal.
    pub shot_noise: bool,
}

impl Default for SensorModel {
    /// A 12-bit high-speed colour camera: 16 000 e⁻ full well, 20 e⁻ read noise, black level 0.
    fn default() -> Self {
        SensorModel {
            full_well_e: 16_000.0,
            read_noise_e: 20.0,
            adc_bits: 12,
            black_level: 0.0,
            shot_noise: true,
        }
    }
}

impl SensorModel {
    /// A camera with black level 0; without `noise` it records the expected signal, quantised
    /// (no shot noise and no read noise).
    pub fn camera(full_well_e: f64, read_noise_e: f64, adc_bits: u32, noise: bool) -> Self {
        SensorModel {
            full_well_e,
            read_noise_e: if noise { read_noise_e } else { 0.0 },
            adc_bits,
            black_level: 0.0,
            shot_noise: noise,
        }
    }

    pub fn validate(&self) -> crate::Result<()> {
        use crate::error::{require_in_range, require_positive};
        require_positive("sensor.full_well_e", self.full_well_e)?;
        require_in_range("sensor.read_noise_e", self.read_noise_e, 0.0, 1e6)?;
        require_in_range("sensor.adc_bits", self.adc_bits as f64, 8.0, 16.0)?;
        let max = self.max_adc() as f64;
        require_in_range("sensor.black_level", self.black_level, 0.0, max)?;
        Ok(())
    }

    /// Largest ADC count, 2^bits − 1.
    pub fn max_adc(&self) -> u32 {
        (1u32 << self.adc_bits) - 1
    }

    /// Electrons per ADC count.
    pub fn gain_e_per_count(&self) -> f64 {
        self.full_well_e / self.max_adc() as f64
    }

    /// One pixel: expected electrons `mean_e` → a 16-bit stored count (the ADC count scaled to
    /// 0…65535, as cameras store 12-bit data in 16-bit files). Saturation: the well holds at
    /// most `full_well_e`; the ADC clips to its range.
    pub fn sample(&self, mean_e: f64, rng: &mut Rng) -> u16 {
        let mean_e = mean_e.max(0.0);
        let mut e = if self.shot_noise && mean_e < GAUSSIAN_SHOT_E {
            rng.poisson(mean_e)
        } else if self.shot_noise {
            // shot and read noise in one normal draw: Poisson(μ) ≈ N(μ, μ) for μ ≥ 1000 e⁻
            // (skewness 1/√μ ≤ 0.03, far below one ADC count of difference)
            let sd = (mean_e + self.read_noise_e * self.read_noise_e).sqrt();
            let e = mean_e + sd * rng.normal();
            if e >= self.full_well_e {
                return u16::MAX;
            }
            return self.quantise(e);
        } else {
            mean_e
        };
        // a full well reads full scale (the ADC's range ends at the full well), whatever the
        // read noise: clipped pixels have one stored value, as in the paper's Fig. 7
        if e >= self.full_well_e {
            return u16::MAX;
        }
        if self.read_noise_e > 0.0 {
            e += self.read_noise_e * rng.normal();
        }
        self.quantise(e)
    }

    /// Electrons (after noise) → ADC count, stored scaled to 16 bits.
    fn quantise(&self, e: f64) -> u16 {
        let max = self.max_adc() as f64;
        // non-negative after the clamp: rounding by truncation of x + ½ (no libm call)
        let counts =
            ((e / self.gain_e_per_count() + self.black_level).clamp(0.0, max) + 0.5) as u64 as f64;
        (counts * 65535.0 / max + 0.5) as u16
    }

    /// The stored 16-bit value of a saturated pixel.
    pub fn saturated_value(&self) -> u16 {
        u16::MAX
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_camera_without_noise_has_neither_shot_nor_read_noise() {
        let d = SensorModel::default();
        let noisy = SensorModel::camera(d.full_well_e, d.read_noise_e, d.adc_bits, true);
        assert_eq!(
            (
                noisy.full_well_e,
                noisy.read_noise_e,
                noisy.adc_bits,
                noisy.shot_noise
            ),
            (d.full_well_e, d.read_noise_e, d.adc_bits, d.shot_noise)
        );
        let quiet = SensorModel::camera(16_000.0, 20.0, 12, false);
        assert_eq!((quiet.read_noise_e, quiet.shot_noise), (0.0, false));
    }

    fn moments(samples: &[f64]) -> (f64, f64) {
        let n = samples.len() as f64;
        let mean = samples.iter().sum::<f64>() / n;
        let var = samples.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0);
        (mean, var)
    }

    #[test]
    fn poisson_mean_and_variance() {
        let mut rng = Rng::from_keys(&[1, 2, 3]);
        for mu in [0.3, 4.0, 9.99, 10.0, 37.5, 1000.0, 2.0e4] {
            let n = 200_000;
            let s: Vec<f64> = (0..n).map(|_| rng.poisson(mu)).collect();
            let (m, v) = moments(&s);
            // standard errors: mean √(μ/n), variance ≈ μ√(2/n)
            assert!(
                (m - mu).abs() < 5.0 * (mu / n as f64).sqrt(),
                "μ={mu} mean {m}"
            );
            assert!(
                (v - mu).abs() < 6.0 * mu * (2.0 / n as f64).sqrt() + 0.01,
                "μ={mu} var {v}"
            );
            assert!(s.iter().all(|&k| k >= 0.0 && k.fract() == 0.0));
        }
        // P(0) for μ = 12 against e^{-μ}·μ^k/k! at k = 12
        let mu = 12.0;
        let n = 400_000;
        let hits = (0..n).filter(|_| rng.poisson(mu) == 12.0).count() as f64 / n as f64;
        let expect = (-mu + 12.0 * f64::ln(mu) - ln_factorial(12.0)).exp();
        assert!(
            (hits - expect).abs() < 5.0 * (expect / n as f64).sqrt(),
            "{hits} {expect}"
        );
    }

    #[test]
    fn normal_moments_and_determinism() {
        let mut rng = Rng::from_keys(&[7]);
        let s: Vec<f64> = (0..200_000).map(|_| rng.normal()).collect();
        let (m, v) = moments(&s);
        assert!(m.abs() < 0.01 && (v - 1.0).abs() < 0.015, "{m} {v}");
        let a: Vec<u64> = (0..5).map(|_| Rng::from_keys(&[1, 2]).next_u64()).collect();
        assert!(a.iter().all(|&x| x == a[0]));
        assert_ne!(
            Rng::from_keys(&[1, 2]).next_u64(),
            Rng::from_keys(&[2, 1]).next_u64()
        );
        assert_ne!(
            Rng::from_keys(&[1, 2]).next_u64(),
            Rng::from_keys(&[1, 3]).next_u64()
        );
    }

    #[test]
    fn ln_factorial_matches_the_sum() {
        let mut s = 0.0;
        for k in 1..200 {
            s += f64::ln(k as f64);
            assert!(
                (ln_factorial(k as f64) - s).abs() < 1e-10 * s.max(1.0),
                "{k}"
            );
        }
    }

    #[test]
    fn sensor_saturates_and_quantises() {
        let sensor = SensorModel::default();
        let mut rng = Rng::from_keys(&[0]);
        assert_eq!(sensor.sample(1e9, &mut rng), u16::MAX);
        assert_eq!(sensor.sample(0.0, &mut Rng::from_keys(&[0])) % 16, 0);
        let quiet = SensorModel {
            shot_noise: false,
            read_noise_e: 0.0,
            ..sensor
        };
        // half the full well → half the 12-bit range, stored ×65535/4095
        let v = quiet.sample(8000.0, &mut rng);
        assert!((v as f64 - 32767.5).abs() < 17.0, "{v}");
        // shot + read noise variance in electrons, below (Poisson) and above (normal) the
        // switch at GAUSSIAN_SHOT_E
        for mean in [400.0, 4000.0] {
            let s: Vec<f64> = (0..100_000)
                .map(|_| sensor.sample(mean, &mut rng) as f64 * sensor.full_well_e / 65535.0)
                .collect();
            let (m, v) = moments(&s);
            let q = sensor.gain_e_per_count();
            let expect = mean + sensor.read_noise_e.powi(2) + q * q / 12.0;
            assert!((m - mean).abs() < 2.0, "{m}");
            assert!((v / expect - 1.0).abs() < 0.03, "{v} vs {expect}");
        }
        assert!(SensorModel {
            adc_bits: 20,
            ..sensor
        }
        .validate()
        .is_err());
    }
}
