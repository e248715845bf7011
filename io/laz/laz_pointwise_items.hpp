#pragma once
// The pointwise item codecs of point formats 0-5 (item versions 1 and 2):
// each item of a record is predicted from the same item of the previous
// record in the chunk and coded in the chunk's one arithmetic stream.
// One class per item and version holds the models and the state both
// directions share; the first record of a chunk is raw and only seeds the
// state (init). Version 1 items decode only: LASzip has written version 2
// since 2011, and so does sspc.
#include <cstdint>
#include <memory>

#include "io/laz/laz_arithmetic_coder.hpp"
#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

class PointwiseItemCodec {
 public:
  virtual ~PointwiseItemCodec() = default;
  // Fresh models and the state of the chunk's first (raw) record.
  virtual void init(const std::uint8_t* first) = 0;
  virtual void decode(ArithmeticDecoder& in, std::uint8_t* item) = 0;
  // Throws Internal for the decode-only versions.
  virtual void encode(ArithmeticEncoder& out, const std::uint8_t* item) = 0;
};

// The codec of `item` (a pointwise type, version 1 or 2; WavePacket13
// version 1); throws VersionUnsupported for any other.
std::unique_ptr<PointwiseItemCodec> make_pointwise_codec(const LazItem& item);

// Per-type factories, one per source file.
std::unique_ptr<PointwiseItemCodec> make_point10_v1();
std::unique_ptr<PointwiseItemCodec> make_point10_v2();
std::unique_ptr<PointwiseItemCodec> make_gpstime11_v1();
std::unique_ptr<PointwiseItemCodec> make_gpstime11_v2();
std::unique_ptr<PointwiseItemCodec> make_rgb12_v1();
std::unique_ptr<PointwiseItemCodec> make_rgb12_v2();
std::unique_ptr<PointwiseItemCodec> make_byte_v1(std::uint16_t size);
std::unique_ptr<PointwiseItemCodec> make_byte_v2(std::uint16_t size);
std::unique_ptr<PointwiseItemCodec> make_wavepacket13_v1();

}  // namespace sspc::io::laz
