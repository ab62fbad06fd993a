// Adam on a flat parameter array, with bias correction; its state is plain data so a
// checkpoint restores it exactly.
#ifndef SRL_CORE_ADAM_H_
#define SRL_CORE_ADAM_H_

#include <cstdint>
#include <vector>

namespace srl {

template <typename T>
class Adam {
 public:
  explicit Adam(int64_t size, double beta1 = 0.9, double beta2 = 0.999, double epsilon = 1e-8);

  // params -= lr * m_hat / (sqrt(v_hat) + epsilon), after folding `grad` into the moments.
  void Step(T* params, const T* grad, double lr);

  int64_t size() const { return static_cast<int64_t>(m_.size()); }
  int64_t steps() const { return steps_; }
  std::vector<T>& first_moment() { return m_; }
  std::vector<T>& second_moment() { return v_; }
  const std::vector<T>& first_moment() const { return m_; }
  const std::vector<T>& second_moment() const { return v_; }
  void set_steps(int64_t steps) { steps_ = steps; }

 private:
  double beta1_, beta2_, epsilon_;
  std::vector<T> m_, v_;
  int64_t steps_ = 0;
};

extern template class Adam<float>;
extern template class Adam<double>;

}  // namespace srl

#endif  // SRL_CORE_ADAM_H_
