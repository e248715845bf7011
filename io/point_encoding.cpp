#include "io/point_encoding.hpp"

#include <cstdint>

#include "io/byte_order.hpp"
#include "io/text_fields.hpp"

namespace sspc::io {
namespace {

template <class T, bool kBig>
void append_binary(std::vector<char>& out, const PointBlock& block, bool normals) {
  const std::size_t start = out.size();
  out.resize(start + block.size() * (normals ? 6 : 3) * sizeof(T));
  auto* p = reinterpret_cast<std::uint8_t*>(out.data() + start);
  for (std::size_t i = 0; i < block.size(); ++i) {
    for (int k = 0; k < 3; ++k, p += sizeof(T)) {
      store<T, kBig>(p, static_cast<T>(block.xyz[3 * i + k]));
    }
    if (!normals) continue;
    for (int k = 0; k < 3; ++k, p += sizeof(T)) {
      store<T, kBig>(p, static_cast<T>(block.normals[3 * i + k]));
    }
  }
}

template <class T>
void append_text(std::vector<char>& out, const PointBlock& block, bool normals,
                 char separator) {
  for (std::size_t i = 0; i < block.size(); ++i) {
    for (int k = 0; k < 3; ++k) {
      const char sep = (k == 2 && !normals) ? '\n' : separator;
      append_number(out, static_cast<T>(block.xyz[3 * i + k]), sep);
    }
    if (!normals) continue;
    for (int k = 0; k < 3; ++k) {
      append_number(out, static_cast<T>(block.normals[3 * i + k]), k == 2 ? '\n' : separator);
    }
  }
}

}  // namespace

void append_binary_records(std::vector<char>& out, const PointBlock& block,
                           RecordLayout layout, bool big_endian) {
  const bool n = layout.normals;
  if (layout.double_precision) {
    big_endian ? append_binary<double, true>(out, block, n)
               : append_binary<double, false>(out, block, n);
  } else {
    big_endian ? append_binary<float, true>(out, block, n)
               : append_binary<float, false>(out, block, n);
  }
}

void append_text_records(std::vector<char>& out, const PointBlock& block,
                         RecordLayout layout, char separator) {
  if (layout.double_precision) {
    append_text<double>(out, block, layout.normals, separator);
  } else {
    append_text<float>(out, block, layout.normals, separator);
  }
}

}  // namespace sspc::io
