#include "api/conversions.hpp"

#include <cstdlib>

#include "sspc/error.hpp"
#include "sspc/sspc.hpp"

namespace sspc {

// The public codes are the container's: one table, checked here.
static_assert(static_cast<int>(ValueType::U8) == static_cast<int>(io::ScalarType::U8));
static_assert(static_cast<int>(ValueType::I64) == static_cast<int>(io::ScalarType::I64));
static_assert(static_cast<int>(ValueType::F32) == static_cast<int>(io::ScalarType::F32));
static_assert(static_cast<int>(ValueType::F64) == static_cast<int>(io::ScalarType::F64));

std::size_t value_size(ValueType type) { return io::scalar_size(api::scalar_type(type)); }
const char* value_type_name(ValueType type) { return io::scalar_type_name(api::scalar_type(type)); }
const char* version() { return SSPC_VERSION; }

namespace api {

io::ScalarType scalar_type(ValueType type) {
  const auto scalar = io::scalar_type_from_code(static_cast<std::uint8_t>(type));
  if (!scalar)
    throw Error(ErrorCode::InvalidArgument,
                "unknown attribute value type " + std::to_string(static_cast<int>(type)));
  return *scalar;
}

ValueType value_type(io::ScalarType type) { return static_cast<ValueType>(type); }

streaming::ProgressSink progress_relay(const ProgressCallback& callback) {
  if (!callback) return {};
  return [callback](const streaming::ProgressEvent& e) {
    const Progress p{e.stage, e.tiles_done, e.tiles_total, e.points_done, e.points_total};
    if (!callback(p)) throw Cancelled();
  };
}

std::string default_temp_parent() {
  const char* tmp = std::getenv("TMPDIR");
  return tmp && *tmp ? std::string(tmp) : std::string("/tmp");
}

}  // namespace api
}  // namespace sspc
