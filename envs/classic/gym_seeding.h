// gym 0.17.3's seeding.np_random(seed) for an integer seed: the list of 32-bit words it
// seeds numpy's legacy RandomState with. GridNav's review layout draws from that stream.
// Header-only: every target that compiles gridnav.cc gets it without another source file.
#ifndef SRL_ENVS_CLASSIC_GYM_SEEDING_H_
#define SRL_ENVS_CLASSIC_GYM_SEEDING_H_

#include <cstdint>
#include <string>
#include <vector>

#include "sha512.h"

namespace srl::classic {

// An integer split into 32-bit words, least significant first, with no zero words at the
// top (so 0 gives {0} and any value below 2^32 a single word).
inline std::vector<uint32_t> Words32LeastFirst(uint64_t value) {
  if (value == 0) return {0};
  std::vector<uint32_t> words;
  for (; value > 0; value >>= 32) words.push_back(static_cast<uint32_t>(value & 0xffffffffULL));
  return words;
}

// The integer hashed from a seed: the SHA-512 digest of the seed's decimal text, of which
// the first 8 bytes are read as a little-endian integer.
inline uint64_t GymHashSeed(uint64_t seed) {
  const Sha512Digest digest = Sha512(std::to_string(seed));
  uint64_t value = 0;
  for (int b = 7; b >= 0; --b) value = (value << 8) | digest[b];
  return value;
}

// The RandomState key of np_random(seed). gym first reduces the seed modulo 2^64 (nothing
// to do for a uint64_t), hashes it as above, and splits the hash into words.
inline std::vector<uint32_t> GymNpRandomKey(uint64_t seed) { return Words32LeastFirst(GymHashSeed(seed)); }

}  // namespace srl::classic

#endif  // SRL_ENVS_CLASSIC_GYM_SEEDING_H_
