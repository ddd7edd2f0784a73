//! The unit tests' one deterministic generator, so that they need no random-number dependency
//! and draw the same numbers on every platform and run. Each test keeps its own seed; every
//! mapping below is the one its tests were written against, so none of their numbers changed
//! when the copies were merged here.

/// A 64-bit linear congruential generator (Knuth's MMIX constants). The state is the last
/// output, readable for tests that pick cases from its low bits.
pub(crate) struct Lcg(pub(crate) u64);

impl Lcg {
    /// Advances the state and returns it.
    pub(crate) fn next_u64(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        self.0
    }

    /// Uniform in `[0, 1)`: the top 53 bits over 2⁵³.
    pub(crate) fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in `[-1, 1)`: the top 53 bits over 2⁵², minus 1.
    pub(crate) fn next_signed(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }

    /// Uniform in `[lo, hi)`: `lo + (hi − lo) · next_f64()`.
    pub(crate) fn next_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next_f64()
    }
}

/// The constants and the mappings, pinned: a change would silently give every test other
/// inputs. The numbers are the MMIX recurrence computed independently (Python integers).
#[test]
fn the_sequence_is_pinned() {
    let mut rng = Lcg(7);
    assert_eq!(rng.next_u64(), 9098160460397411210);
    assert_eq!(rng.next_u64(), 17628806926561717905);
    let (mut a, mut b, mut c) = (Lcg(7), Lcg(7), Lcg(7));
    assert_eq!(a.next_f64(), 0.4932122668392295);
    assert_eq!(b.next_signed(), -0.013575466321541052);
    assert_eq!(c.next_in(-1.0, 1.0), -1.0 + 2.0 * 0.4932122668392295);
}
