//! Numbers as records write them: the shortest text that reads back to the same bits (ryu's
//! form: `0.015625`, `-1.2e-7`, `3.0`). Long records write millions of numbers; `core::fmt`
//! allocates a `String` per value and its shortest-digit search is several times slower.

/// Appends the shortest text of `v` that parses back to the same bits (`inf`, `-inf`, `NaN`
/// for the non-finite, which records never hold: they are refused before they are written).
pub fn push_shortest(out: &mut Vec<u8>, v: f64) {
    let mut buffer = ryu::Buffer::new();
    out.extend_from_slice(buffer.format(v).as_bytes());
}

#[cfg(test)]
mod tests {
    use super::push_shortest;
    use rand::{Rng, SeedableRng};

    fn round_trip(v: f64) -> f64 {
        let mut out = Vec::new();
        push_shortest(&mut out, v);
        std::str::from_utf8(&out).unwrap().parse().unwrap()
    }

    #[test]
    fn reads_back_bit_exactly() {
        let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(7);
        let edges = [0.0, -0.0, 1.0, 0.1, 1e16, 1e-5, 5e-324, f64::MIN_POSITIVE, f64::MAX, f64::MIN];
        let random = (0..200_000).map(|_| f64::from_bits(rng.random::<u64>())).filter(|v| v.is_finite());
        for v in edges.into_iter().chain(random) {
            assert_eq!(round_trip(v).to_bits(), v.to_bits(), "bits {:#x}", v.to_bits());
        }
        assert!(round_trip(f64::INFINITY).is_infinite() && round_trip(f64::NAN).is_nan());
    }

    #[test]
    fn shortest_and_plain() {
        let text = |v: f64| {
            let mut out = Vec::new();
            push_shortest(&mut out, v);
            String::from_utf8(out).unwrap()
        };
        assert_eq!(text(0.015625), "0.015625");
        assert_eq!(text(2047.0 / 64.0), "31.984375");
        assert_eq!(text(-1.2e-7), "-1.2e-7");
        assert_eq!(text(0.1), "0.1");
        assert_eq!(text(3.0), "3.0");
    }
}
