// What the Point14 encoder and decoder share: the record layout, the
// streaming median, the return-map table and a channel's fresh state.
#include <cstring>

#include "io/byte_order.hpp"
#include "io/laz/layered_item_codecs.hpp"

namespace sspc::io::laz::layered {

void Point14::load(const std::uint8_t* p) {
  x = load_le<std::int32_t>(p);
  y = load_le<std::int32_t>(p + 4);
  z = load_le<std::int32_t>(p + 8);
  intensity = load_le<std::uint16_t>(p + 12);
  return_number = p[14] & 0x0F;
  number_of_returns = p[14] >> 4;
  classification_flags = p[15] & 0x0F;
  scanner_channel = (p[15] >> 4) & 0x03;
  scan_direction = (p[15] >> 6) & 1;
  edge_of_flight_line = p[15] >> 7;
  classification = p[16];
  user_data = p[17];
  scan_angle = load_le<std::int16_t>(p + 18);
  point_source = load_le<std::uint16_t>(p + 20);
  gps_time = load_le<std::uint64_t>(p + 22);
}

void Point14::store(std::uint8_t* p) const {
  store_le<std::int32_t>(p, x);
  store_le<std::int32_t>(p + 4, y);
  store_le<std::int32_t>(p + 8, z);
  store_le<std::uint16_t>(p + 12, intensity);
  p[14] = static_cast<std::uint8_t>(return_number | number_of_returns << 4);
  p[15] = static_cast<std::uint8_t>(classification_flags | scanner_channel << 4 |
                                    scan_direction << 6 | edge_of_flight_line << 7);
  p[16] = classification;
  p[17] = user_data;
  store_le<std::int16_t>(p + 18, scan_angle);
  store_le<std::uint16_t>(p + 20, point_source);
  store_le<std::uint64_t>(p + 22, gps_time);
}

namespace {

// [number of returns][return number] -> one of 6 classes (single, first,
// last, intermediate and the odd cases), as the format fixes it.
constexpr std::uint8_t kReturnMap6[16][16] = {
    {0, 1, 2, 3, 4, 5, 3, 4, 4, 5, 5, 5, 5, 5, 5, 5},
    {1, 0, 1, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3, 3},
    {2, 1, 2, 4, 4, 4, 4, 4, 4, 4, 4, 3, 3, 3, 3, 3},
    {3, 3, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {3, 3, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4, 4},
    {4, 3, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4, 4},
    {5, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 4, 4, 4, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 4, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5, 4},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5, 5},
    {5, 3, 3, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 4, 5, 5},
};

}  // namespace

std::uint32_t return_map_6(std::uint32_t n, std::uint32_t r) { return kReturnMap6[n & 15][r & 15]; }

Point14Channel::Point14Channel(const Point14& seed)
    : last(seed), changed_values(8, ArithmeticSymbolModel(128)) {
  last.gps_time_change = false;
  last_z.fill(seed.z);
  last_intensity.fill(seed.intensity);
  gps_sequences.time[0] = seed.gps_time;
}

}  // namespace sspc::io::laz::layered
