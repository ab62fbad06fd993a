// SHA-512 (FIPS 180-4) of a byte string. GridNav's review layout needs it to turn its seed
// into a generator key the way gym's seeding does (gym_seeding.h).
// Header-only: every target that compiles gridnav.cc gets it without another source file.
#ifndef SRL_ENVS_CLASSIC_SHA512_H_
#define SRL_ENVS_CLASSIC_SHA512_H_

#include <array>
#include <cstddef>
#include <cstdint>
#include <string_view>

namespace srl::classic {

using Sha512Digest = std::array<uint8_t, 64>;

namespace sha512_detail {

inline constexpr uint64_t kRoundConstants[80] = {
    0x428a2f98d728ae22ULL, 0x7137449123ef65cdULL, 0xb5c0fbcfec4d3b2fULL, 0xe9b5dba58189dbbcULL, 0x3956c25bf348b538ULL,
    0x59f111f1b605d019ULL, 0x923f82a4af194f9bULL, 0xab1c5ed5da6d8118ULL, 0xd807aa98a3030242ULL, 0x12835b0145706fbeULL,
    0x243185be4ee4b28cULL, 0x550c7dc3d5ffb4e2ULL, 0x72be5d74f27b896fULL, 0x80deb1fe3b1696b1ULL, 0x9bdc06a725c71235ULL,
    0xc19bf174cf692694ULL, 0xe49b69c19ef14ad2ULL, 0xefbe4786384f25e3ULL, 0x0fc19dc68b8cd5b5ULL, 0x240ca1cc77ac9c65ULL,
    0x2de92c6f592b0275ULL, 0x4a7484aa6ea6e483ULL, 0x5cb0a9dcbd41fbd4ULL, 0x76f988da831153b5ULL, 0x983e5152ee66dfabULL,
    0xa831c66d2db43210ULL, 0xb00327c898fb213fULL, 0xbf597fc7beef0ee4ULL, 0xc6e00bf33da88fc2ULL, 0xd5a79147930aa725ULL,
    0x06ca6351e003826fULL, 0x142929670a0e6e70ULL, 0x27b70a8546d22ffcULL, 0x2e1b21385c26c926ULL, 0x4d2c6dfc5ac42aedULL,
    0x53380d139d95b3dfULL, 0x650a73548baf63deULL, 0x766a0abb3c77b2a8ULL, 0x81c2c92e47edaee6ULL, 0x92722c851482353bULL,
    0xa2bfe8a14cf10364ULL, 0xa81a664bbc423001ULL, 0xc24b8b70d0f89791ULL, 0xc76c51a30654be30ULL, 0xd192e819d6ef5218ULL,
    0xd69906245565a910ULL, 0xf40e35855771202aULL, 0x106aa07032bbd1b8ULL, 0x19a4c116b8d2d0c8ULL, 0x1e376c085141ab53ULL,
    0x2748774cdf8eeb99ULL, 0x34b0bcb5e19b48a8ULL, 0x391c0cb3c5c95a63ULL, 0x4ed8aa4ae3418acbULL, 0x5b9cca4f7763e373ULL,
    0x682e6ff3d6b2b8a3ULL, 0x748f82ee5defb2fcULL, 0x78a5636f43172f60ULL, 0x84c87814a1f0ab72ULL, 0x8cc702081a6439ecULL,
    0x90befffa23631e28ULL, 0xa4506cebde82bde9ULL, 0xbef9a3f7b2c67915ULL, 0xc67178f2e372532bULL, 0xca273eceea26619cULL,
    0xd186b8c721c0c207ULL, 0xeada7dd6cde0eb1eULL, 0xf57d4f7fee6ed178ULL, 0x06f067aa72176fbaULL, 0x0a637dc5a2c898a6ULL,
    0x113f9804bef90daeULL, 0x1b710b35131c471bULL, 0x28db77f523047d84ULL, 0x32caab7b40c72493ULL, 0x3c9ebe0a15c9bebcULL,
    0x431d67c49c100d4cULL, 0x4cc5d4becb3e42b6ULL, 0x597f299cfc657e2aULL, 0x5fcb6fab3ad6faecULL, 0x6c44198c4a475817ULL};

inline constexpr uint64_t Rotr(uint64_t x, int n) { return (x >> n) | (x << (64 - n)); }

// One 128-byte block into the eight state words.
inline void Compress(std::array<uint64_t, 8>& h, const uint8_t* block) {
  uint64_t w[80];
  for (int t = 0; t < 16; ++t) {
    w[t] = 0;
    for (int b = 0; b < 8; ++b) w[t] = (w[t] << 8) | block[8 * t + b];  // big-endian words
  }
  for (int t = 16; t < 80; ++t) {
    const uint64_t s0 = Rotr(w[t - 15], 1) ^ Rotr(w[t - 15], 8) ^ (w[t - 15] >> 7);
    const uint64_t s1 = Rotr(w[t - 2], 19) ^ Rotr(w[t - 2], 61) ^ (w[t - 2] >> 6);
    w[t] = w[t - 16] + s0 + w[t - 7] + s1;
  }
  uint64_t a = h[0], b = h[1], c = h[2], d = h[3], e = h[4], f = h[5], g = h[6], k = h[7];
  for (int t = 0; t < 80; ++t) {
    const uint64_t sum1 = Rotr(e, 14) ^ Rotr(e, 18) ^ Rotr(e, 41);
    const uint64_t choose = (e & f) ^ (~e & g);
    const uint64_t t1 = k + sum1 + choose + kRoundConstants[t] + w[t];
    const uint64_t sum0 = Rotr(a, 28) ^ Rotr(a, 34) ^ Rotr(a, 39);
    const uint64_t majority = (a & b) ^ (a & c) ^ (b & c);
    const uint64_t t2 = sum0 + majority;
    k = g, g = f, f = e, e = d + t1, d = c, c = b, b = a, a = t1 + t2;
  }
  h[0] += a, h[1] += b, h[2] += c, h[3] += d, h[4] += e, h[5] += f, h[6] += g, h[7] += k;
}

}  // namespace sha512_detail

// The 64-byte digest of `message` (its bytes as they are, no text encoding applied).
inline Sha512Digest Sha512(std::string_view message) {
  std::array<uint64_t, 8> h = {0x6a09e667f3bcc908ULL, 0xbb67ae8584caa73bULL, 0x3c6ef372fe94f82bULL,
                               0xa54ff53a5f1d36f1ULL, 0x510e527fade682d1ULL, 0x9b05688c2b3e6c1fULL,
                               0x1f83d9abfb41bd6bULL, 0x5be0cd19137e2179ULL};
  const auto* bytes = reinterpret_cast<const uint8_t*>(message.data());
  const size_t n = message.size();
  size_t done = 0;
  for (; done + 128 <= n; done += 128) sha512_detail::Compress(h, bytes + done);

  // Padding: the rest, a 1 bit, zeros, and the message length in bits as a 128-bit
  // big-endian number, filling one or two final blocks.
  uint8_t tail[256] = {};
  const size_t rest = n - done;
  for (size_t i = 0; i < rest; ++i) tail[i] = bytes[done + i];
  tail[rest] = 0x80;
  const size_t tail_size = rest + 1 + 16 <= 128 ? 128 : 256;
  const uint64_t bits_low = static_cast<uint64_t>(n) << 3;
  const uint64_t bits_high = static_cast<uint64_t>(n) >> 61;
  for (int b = 0; b < 8; ++b) {
    tail[tail_size - 16 + b] = static_cast<uint8_t>(bits_high >> (56 - 8 * b));
    tail[tail_size - 8 + b] = static_cast<uint8_t>(bits_low >> (56 - 8 * b));
  }
  for (size_t off = 0; off < tail_size; off += 128) sha512_detail::Compress(h, tail + off);

  Sha512Digest digest;
  for (int i = 0; i < 8; ++i)
    for (int b = 0; b < 8; ++b) digest[8 * i + b] = static_cast<uint8_t>(h[i] >> (56 - 8 * b));
  return digest;
}

}  // namespace srl::classic

#endif  // SRL_ENVS_CLASSIC_SHA512_H_
