#include "geograd/core/random.h"

namespace geograd {
Rng& global_rng() {
  static Rng rng(0);
  return rng;
}
void manual_seed(uint64_t seed) { global_rng().reseed(seed); }
}  // namespace geograd
