// FNV-1a, a small stable 64-bit hash: the RNG's stream names, the host's checkpoint checksums.
#ifndef SRL_SDK_HASH_H_
#define SRL_SDK_HASH_H_

#include <cstdint>
#include <string_view>

namespace srl {

inline constexpr uint64_t kFnv1a64Start = 0xcbf29ce484222325ULL;

// The hash of `bytes`; pass the hash of what came before as `h` to hash a stream in pieces.
inline uint64_t Fnv1a64(std::string_view bytes, uint64_t h = kFnv1a64Start) {
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

}  // namespace srl

#endif  // SRL_SDK_HASH_H_
