#pragma once
// Scalar quantization of sparse coefficients with a dead zone: small
// coefficients become zero (and cost only their "unused" flag), which is
// where most of the rate goes at scanner precision.
#include "engine/codec/seed_record.hpp"
#include "engine/dictionary/sparse_code.hpp"

namespace sspc::engine {

class CoefficientQuantizer {
 public:
  CoefficientQuantizer(double step, double dead_zone)
      : step_(step), dead_zone_(dead_zone) {}
  double step() const { return step_; }

  // Atoms of the result ascend; zero levels are dropped.
  QuantizedCode quantize(const SparseCode& code) const;
  SparseCode dequantize(const QuantizedCode& code) const;

 private:
  double step_;
  double dead_zone_;
};

}  // namespace sspc::engine
