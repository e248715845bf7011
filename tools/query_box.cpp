#include "tools/query_box.hpp"

#include <cmath>
#include <string>

#include "error/error.hpp"

namespace sspc::tools {

streaming::QueryBox query_box(const std::vector<double>& v) {
  if (v.size() != 6)
    throw Error(ErrorCode::InvalidArgument,
                "--bbox takes six numbers x0,y0,z0,x1,y1,z1, got " + std::to_string(v.size()));
  streaming::QueryBox q;
  for (int a = 0; a < 3; ++a) {
    q.min[a] = v[a];
    q.max[a] = v[3 + a];
    // A side may be open (-inf as a minimum, inf as a maximum): a 2-D box
    // leaves z open.
    const bool usable = !std::isnan(q.min[a]) && !std::isnan(q.max[a]) && q.min[a] != HUGE_VAL &&
                        q.max[a] != -HUGE_VAL && q.min[a] <= q.max[a];
    if (!usable)
      throw Error(ErrorCode::InvalidArgument, std::string("--bbox: ") + "xyz"[a] +
                                                  " range must have min <= max (-inf and inf leave a side open)");
  }
  return q;
}

}  // namespace sspc::tools
