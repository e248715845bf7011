#include "engine/codec/coefficient_quantizer.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace sspc::engine {

QuantizedCode CoefficientQuantizer::quantize(const SparseCode& code) const {
  std::vector<std::size_t> order(code.atoms.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::sort(order.begin(), order.end(),
            [&](std::size_t a, std::size_t b) { return code.atoms[a] < code.atoms[b]; });
  QuantizedCode q;
  for (std::size_t k : order) {
    const double x = std::abs(code.values[k]) / step_ + 0.5 - dead_zone_;
    const auto level = static_cast<std::int32_t>(std::min(std::floor(x), double{1 << 23}));
    if (level <= 0) continue;
    q.atoms.push_back(code.atoms[k]);
    q.levels.push_back(code.values[k] < 0 ? -level : level);
  }
  return q;
}

SparseCode CoefficientQuantizer::dequantize(const QuantizedCode& q) const {
  SparseCode code;
  code.atoms = q.atoms;
  code.values.resize(q.levels.size());
  for (std::size_t k = 0; k < q.levels.size(); ++k) code.values[k] = q.levels[k] * step_;
  return code;
}

QuantizedCode quantized_patch_code(const BatchOmp& omp, const Eigen::Ref<const Eigen::VectorXd>& y,
                                   const OmpOptions& options, const CoefficientQuantizer& quantizer,
                                   SparseCode& code, OmpWorkspace& workspace) {
  omp.encode(y, options, code, workspace);
  QuantizedCode q = quantizer.quantize(code);
  if (q.atoms.size() < code.atoms.size() && !q.atoms.empty()) {
    omp.encode_with_support(y, q.atoms, code, workspace);
    q = quantizer.quantize(code);
  }
  return q;
}

}  // namespace sspc::engine
