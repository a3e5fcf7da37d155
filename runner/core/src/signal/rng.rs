//! The one random generator all signals use.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// ChaCha8 (rand_chacha): a portable, value-stable stream cipher generator, so a seed gives the
/// same signal on every machine and platform. Seeded with [`signal_rng`].
pub type SignalRng = ChaCha8Rng;

/// The generator for `seed` (`ChaCha8Rng::seed_from_u64`).
pub fn signal_rng(seed: u64) -> SignalRng {
    ChaCha8Rng::seed_from_u64(seed)
}
