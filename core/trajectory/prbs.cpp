#include "core/trajectory/prbs.h"

#include <cmath>
#include <initializer_list>

#include "core/common/validation.h"

namespace rigbench {

namespace {

// Feedback taps (1-based bit positions, x^n + ... polynomials) of maximal-length registers,
// Xilinx XAPP052 table; index = register length.
const std::initializer_list<int> kTaps[] = {{},
                                            {},
                                            {2, 1},
                                            {3, 2},
                                            {4, 3},
                                            {5, 3},
                                            {6, 5},
                                            {7, 6},
                                            {8, 6, 5, 4},
                                            {9, 5},
                                            {10, 7},
                                            {11, 9},
                                            {12, 6, 4, 1},
                                            {13, 4, 3, 1},
                                            {14, 5, 3, 1},
                                            {15, 14},
                                            {16, 15, 13, 4},
                                            {17, 14},
                                            {18, 11},
                                            {19, 6, 2, 1},
                                            {20, 17}};

constexpr int kMaxRegisterLength = 20;

}  // namespace

Prbs::Prbs(double offset, double amplitude, double bitPeriod, int registerLength,
           std::uint32_t seed, double duration)
    : offset_(offset), amplitude_(amplitude), bitPeriod_(bitPeriod), duration_(duration) {
  Validator v("Prbs");
  v.finite("offset", offset).finite("amplitude", amplitude).positive("bitPeriod", bitPeriod);
  v.positive("duration", duration);
  v.inRange("registerLength", registerLength, 2, kMaxRegisterLength);
  v.throwIfInvalid();
  const int n = registerLength;
  const std::uint32_t mask = (std::uint32_t{1} << n) - 1u;
  Validator seedCheck("Prbs");
  seedCheck.require((seed & mask) != 0u, "seed", seed,
                    "its low registerLength bits must not all be 0");
  seedCheck.throwIfInvalid();

  // Fibonacci register shifting right: the output is bit 0, the feedback (XOR of the taps) enters
  // at bit n - 1.
  const std::size_t length = (std::size_t{1} << n) - 1u;
  bits_.resize(length);
  std::uint32_t state = seed & mask;
  for (std::size_t k = 0; k < length; ++k) {
    bits_[k] = (state & 1u) != 0u ? 1 : -1;
    std::uint32_t feedback = 0u;
    for (int tap : kTaps[n]) feedback ^= state >> (n - tap);
    state = (state >> 1) | ((feedback & 1u) << (n - 1));
  }
}

int Prbs::bit(std::uint64_t k) const noexcept { return bits_[k % bits_.size()]; }

TrajectorySample Prbs::sample(double t) const noexcept {
  if (t < 0.0 || t > duration_) return {offset_, 0.0, 0.0};
  const auto k = static_cast<std::uint64_t>(std::floor(t / bitPeriod_));
  return {offset_ + amplitude_ * bit(k), 0.0, 0.0};
}

}  // namespace rigbench
