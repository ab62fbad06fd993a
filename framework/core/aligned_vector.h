// A std::vector whose storage is aligned as Eigen aligns its own. Eigen peels unaligned
// leading elements off vectorized loops, so the rounding of a reduction over a Map can
// depend on where malloc put the buffer; every array the networks read or write lives in
// aligned storage so that results are bit-identical from run to run.
#ifndef SRL_CORE_ALIGNED_VECTOR_H_
#define SRL_CORE_ALIGNED_VECTOR_H_

#include <Eigen/Core>
#include <vector>

namespace srl {

template <typename T>
using AlignedVector = std::vector<T, Eigen::aligned_allocator<T>>;

}  // namespace srl

#endif  // SRL_CORE_ALIGNED_VECTOR_H_
