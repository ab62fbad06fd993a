// An array of doubles the host lends a plugin for one call, fenced so that a plugin that
// writes a different count than its spec declares is caught: a few canary words on each
// side reveal a write just past either end, the canary left in an element reveals one
// that was not written, and an inaccessible page after the end turns a far overrun (or a
// read past the end) into a crash reported as that plugin call's (fatal_signal.h).
#ifndef SRL_HOST_FENCED_ARRAY_H_
#define SRL_HOST_FENCED_ARRAY_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>

namespace srl::host {

class FencedArray {
 public:
  // Where the writes the plugin may not make are watched.
  enum class Fence {
    kWrites,  // canary words on both sides, then the inaccessible page
    kReads,   // the last element right before the inaccessible page (the plugin only reads)
  };
  // `size` elements, every one holding the canary. Throws std::bad_alloc.
  FencedArray(size_t size, Fence fence);
  ~FencedArray();
  FencedArray(const FencedArray&) = delete;
  FencedArray& operator=(const FencedArray&) = delete;

  double* data() const { return data_; }
  size_t size() const { return size_; }
  std::span<const double> values() const { return {data_, size_}; }

  // Puts the canary in every element again, before a call that must write them all.
  void Arm();
  // The offset (from the first element, so negative before it) of the first canary word
  // that a call overwrote; nullopt when all are intact.
  std::optional<std::ptrdiff_t> FirstOverwrittenGuard() const;
  // Whether element `i` still holds the canary, i.e. the call did not write it.
  bool Unwritten(size_t i) const;

  // The guard words on each side of a kWrites array.
  static constexpr size_t kGuardWords = 8;

 private:
  size_t size_;
  size_t guard_words_;
  void* mapping_ = nullptr;
  size_t mapping_bytes_ = 0;
  double* data_ = nullptr;
};

}  // namespace srl::host

#endif  // SRL_HOST_FENCED_ARRAY_H_
