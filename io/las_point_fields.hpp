#pragma once
// Where each attribute sits in a LAS point record, for point formats 0-10
// and the extra bytes a LAS 1.4 "extra bytes" record describes, so the
// reader and the writer share one table. A field is a whole little-endian
// value at a byte offset, or `bits` bits from bit `shift` of one byte.
//
// Formats 0-5 (bytes from the record start; 20 for format 0):
//   12 intensity u16; 14 return number (bits 0-2), number of returns (3-5),
//   scan direction (6), edge of flight line (7); 15 classification (0-4),
//   synthetic (5), key-point (6), withheld (7); 16 scan angle rank i8;
//   17 user data u8; 18 point source id u16; GPS time f64 at 20 (1, 3, 4,
//   5); red, green, blue u16 at 20 (2) or 28 (3, 5); wave packets at 28 (4)
//   or 34 (5).
// Formats 6-10 (30 bytes for format 6):
//   12 intensity u16; 14 return number (0-3), number of returns (4-7);
//   15 synthetic (0), key-point (1), withheld (2), overlap (3), scanner
//   channel (4-5), scan direction (6), edge of flight line (7);
//   16 classification u8; 17 user data u8; 18 scan angle i16 (0.006°);
//   20 point source id u16; 22 GPS time f64; red, green, blue u16 at 30
//   (7, 8, 10); NIR u16 at 36 (8, 10); wave packets at 30 (9) or 38 (10).
// Wave packets point into waveform data that is not kept: they are not
// read as attributes, and a writer leaves them out (format 4 goes out as
// 1, 5 as 3, 9 as 6, 10 as 8).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "io/point_attributes.hpp"

namespace sspc::io {

struct LasFieldSlot {
  AttributeField field;
  std::uint16_t offset = 0;  // byte in the record
  std::uint8_t shift = 0;    // for bit fields
  std::uint8_t bits = 0;     // 0: the whole value of field.type
  bool operator==(const LasFieldSlot&) const = default;
};

// The standard attributes of a point format, in record order.
std::vector<LasFieldSlot> las_standard_slots(std::uint8_t point_format);
bool las_has_wave_packets(std::uint8_t point_format);
// The format a writer puts out for `point_format`: the same without wave
// packets.
std::uint8_t las_format_without_waves(std::uint8_t point_format);

// The extra bytes from `first_offset` (the standard record length) to
// `record_length`, from the data of an extra-bytes record (192 bytes per
// descriptor; none: empty data). Typed descriptors (data types 1-10) give
// a field of their name, the deprecated arrays (11-30) one per value
// ("<name>_0", "<name>_1", ...); undocumented bytes (type 0, and bytes no
// descriptor covers) give "extra_<byte>" fields of u8. Throws Corrupted
// naming `name` when the descriptors run past the record length, give an
// unknown type, or two share a name.
// A name the standard fields (`standard`) or an earlier extra field
// already have is prefixed "extra_" (an extra "Intensity" of format 3
// becomes "extra_intensity").
std::vector<LasFieldSlot> las_extra_slots(std::span<const std::uint8_t> descriptors,
                                          std::uint16_t first_offset, std::uint16_t record_length,
                                          const std::vector<LasFieldSlot>& standard, const std::string& name);

// The data of an extra-bytes record describing `fields` (typed, no scale,
// in order).
std::vector<std::uint8_t> las_extra_bytes_descriptors(const std::vector<AttributeField>& fields);

// Reads the slots' values of records [0, count) (`stride` bytes apart from
// `records`) into rows [0, count) of `table`, whose field i is slot i, slot
// by slot.
void read_las_slots(const std::vector<LasFieldSlot>& slots, const std::uint8_t* records, std::size_t stride,
                    std::size_t count, AttributeTable& table);

// Writes into records [begin, end) (`stride` bytes apart from `records`,
// record 0's) the values of rows [begin, end) of `table`, field by field: slot i takes field
// source[i] of the table, or nothing when source[i] < 0 (the record keeps
// what it holds there). One pass over each column, its type looked at once,
// rather than every field of every record in turn: on a decoded LAS scan
// of 16 fields that packing was three times the time of the records'
// coordinates. A value that does not fit its slot (a class of 32 in format
// 0-5's five bits) is returned, not thrown: the caller, which writes other
// parts of the records, reports the first of all misfits, as a writer
// going point after point would meet them.
struct LasSlotMisfit {
  std::size_t row = 0;   // the first row with a value that does not fit
  std::string message;   // "<field> <value> does not fit its LAS field (lo..hi)"
};
std::optional<LasSlotMisfit> write_las_slots(const std::vector<LasFieldSlot>& slots, const std::vector<int>& source,
                                             const AttributeTable& table, std::size_t begin, std::size_t end,
                                             std::uint8_t* records, std::size_t stride);

}  // namespace sspc::io
