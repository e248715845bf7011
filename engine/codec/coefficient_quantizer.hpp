#pragma once
// Scalar quantization of sparse coefficients with a dead zone: small
// coefficients become zero (and cost only their "unused" flag), which is
// where most of the rate goes at scanner precision.
#include <Eigen/Core>

#include "engine/codec/seed_record.hpp"
#include "engine/dictionary/batch_omp.hpp"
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

// A patch's code as a file stores it: OMP of the weighted heights y over the
// stored atoms, quantized; where the dead zone removed atoms, the survivors
// take up their share and are quantized again. `code` is scratch.
QuantizedCode quantized_patch_code(const BatchOmp& omp, const Eigen::Ref<const Eigen::VectorXd>& y,
                                   const OmpOptions& options, const CoefficientQuantizer& quantizer,
                                   SparseCode& code, OmpWorkspace& workspace);

}  // namespace sspc::engine
