// MT19937, the Mersenne Twister of Matsumoto and Nishimura, seeded from a key of 32-bit
// words by their init_by_array, as numpy's legacy RandomState seeds it from a list of
// integers. The 32-bit outputs under GridNav's review layout (numpy_legacy_random.h).
// Header-only: every target that compiles gridnav.cc gets it without another source file.
#ifndef SRL_ENVS_CLASSIC_MT19937_H_
#define SRL_ENVS_CLASSIC_MT19937_H_

#include <algorithm>
#include <array>
#include <cstdint>
#include <span>
#include <stdexcept>

namespace srl::classic {

class Mt19937 {
 public:
  static constexpr int kStateWords = 624;

  // The generator of init_by_array(key): a nonempty key, which is folded into the state
  // seeded with 19650218.
  explicit Mt19937(std::span<const uint32_t> key) {
    if (key.empty()) throw std::invalid_argument("Mt19937: the init_by_array key is empty");
    SeedWord(19650218U);
    const int length = static_cast<int>(key.size());
    int i = 1, j = 0;
    for (int k = std::max(kStateWords, length); k > 0; --k) {
      mt_[i] = (mt_[i] ^ ((mt_[i - 1] ^ (mt_[i - 1] >> 30)) * 1664525U)) + key[j] + static_cast<uint32_t>(j);
      ++i, ++j;
      if (i >= kStateWords) mt_[0] = mt_[kStateWords - 1], i = 1;
      if (j >= length) j = 0;
    }
    for (int k = kStateWords - 1; k > 0; --k) {
      mt_[i] = (mt_[i] ^ ((mt_[i - 1] ^ (mt_[i - 1] >> 30)) * 1566083941U)) - static_cast<uint32_t>(i);
      ++i;
      if (i >= kStateWords) mt_[0] = mt_[kStateWords - 1], i = 1;
    }
    mt_[0] = 0x80000000U;  // a nonzero state whatever the key
    pos_ = kStateWords;
  }

  // The next tempered 32-bit output.
  uint32_t NextU32() {
    if (pos_ >= kStateWords) Twist();
    uint32_t y = mt_[pos_++];
    y ^= y >> 11;
    y ^= (y << 7) & 0x9d2c5680U;
    y ^= (y << 15) & 0xefc60000U;
    y ^= y >> 18;
    return y;
  }

 private:
  // init_genrand: the linear-congruential fill that init_by_array starts from.
  void SeedWord(uint32_t seed) {
    mt_[0] = seed;
    for (int i = 1; i < kStateWords; ++i)
      mt_[i] = 1812433253U * (mt_[i - 1] ^ (mt_[i - 1] >> 30)) + static_cast<uint32_t>(i);
  }

  // Regenerates all 624 words.
  void Twist() {
    constexpr int kShift = 397;
    constexpr uint32_t kMatrix = 0x9908b0dfU, kUpper = 0x80000000U, kLower = 0x7fffffffU;
    for (int i = 0; i < kStateWords; ++i) {
      const uint32_t y = (mt_[i] & kUpper) | (mt_[(i + 1) % kStateWords] & kLower);
      mt_[i] = mt_[(i + kShift) % kStateWords] ^ (y >> 1) ^ ((y & 1U) ? kMatrix : 0U);
    }
    pos_ = 0;
  }

  std::array<uint32_t, kStateWords> mt_{};
  int pos_ = kStateWords;
};

}  // namespace srl::classic

#endif  // SRL_ENVS_CLASSIC_MT19937_H_
