#include "fenced_array.h"

#include <sys/mman.h>
#include <unistd.h>

#include <bit>
#include <new>

namespace srl::host {
namespace {

// A quiet NaN with a payload no computation produces; a plugin that writes a NaN is
// refused by the host's finiteness check in any case.
constexpr uint64_t kCanaryBits = 0x7ffa'5352'4c00'0f1dULL;

bool IsCanary(double x) { return std::bit_cast<uint64_t>(x) == kCanaryBits; }

}  // namespace

FencedArray::FencedArray(size_t size, Fence fence)
    : size_(size), guard_words_(fence == Fence::kWrites ? kGuardWords : 0) {
  const size_t page = static_cast<size_t>(::sysconf(_SC_PAGESIZE));
  const size_t used = (2 * guard_words_ + size_) * sizeof(double);
  const size_t region = (used + page - 1) / page * page;
  mapping_bytes_ = region + page;
  mapping_ = ::mmap(nullptr, mapping_bytes_, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  if (mapping_ == MAP_FAILED) {
    mapping_ = nullptr;
    throw std::bad_alloc();
  }
  char* end = static_cast<char*>(mapping_) + region;
  if (::mprotect(end, page, PROT_NONE) != 0) {
    ::munmap(mapping_, mapping_bytes_);
    throw std::bad_alloc();
  }
  // the trailing guard (or, for reads, the last element) ends where the page begins
  data_ = reinterpret_cast<double*>(end) - guard_words_ - size_;
  double* const first = data_ - guard_words_;
  for (size_t i = 0; i < 2 * guard_words_ + size_; ++i) first[i] = std::bit_cast<double>(kCanaryBits);
}

FencedArray::~FencedArray() { ::munmap(mapping_, mapping_bytes_); }

void FencedArray::Arm() {
  for (size_t i = 0; i < size_; ++i) data_[i] = std::bit_cast<double>(kCanaryBits);
}

std::optional<std::ptrdiff_t> FencedArray::FirstOverwrittenGuard() const {
  const auto guards = static_cast<std::ptrdiff_t>(guard_words_);
  for (std::ptrdiff_t i = -guards; i < 0; ++i) {
    if (!IsCanary(data_[i])) return i;
  }
  const auto n = static_cast<std::ptrdiff_t>(size_);
  for (std::ptrdiff_t i = n; i < n + guards; ++i) {
    if (!IsCanary(data_[i])) return i;
  }
  return std::nullopt;
}

bool FencedArray::Unwritten(size_t i) const { return IsCanary(data_[i]); }

}  // namespace srl::host
