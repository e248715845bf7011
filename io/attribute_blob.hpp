#pragma once
// The bytes of a container's attributes (format version 6; docs/format.md
// is the normative text): the attribute blob after the metadata blob, which
// says what each attribute is and how its streams are coded, and the
// attribute section of each tile frame, a counted list of streams, each
// with the attribute it belongs to and its size, so a reader takes the
// streams it wants and skips the others unread.
//
// Attribute blob:
//   u8 blob version (1) | u16 count A (1..1024) | A entries:
//   u8 name length (1..64) | name (snake_case ASCII) | u8 scalar type
//   (1..10, io::ScalarType) | u8 kind (0 continuous, 1 categorical) |
//   u8 coder | f64 step (finite, > 0 for continuous; 0 for categorical) |
//   u8 flags: bit 0 "adaptive" (continuous only): each tile codes within
//   step * 2^k, k its own; other bits reserved, 0
// A coder id a reader does not know is VersionUnsupported when that
// attribute is asked for, and skipped otherwise.
//
// Attribute section (the frame bytes after the payload, before their
// XXH64):
//   u16 stream count S (<= A) | S times: u16 attribute (strictly
//   increasing, < A), u8 step exponent k (0..40; 0 unless the attribute is
//   adaptive), u32 size | the S streams, in that order, filling the section
//   exactly.
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include "io/point_attributes.hpp"

namespace sspc::io {

// How an attribute's streams are coded. Pinned values.
enum class AttributeCoder : std::uint8_t {
  // Values given to the decoded points from the nearest input points and
  // coded in the order of those points (engine/attributes).
  Resampled = 0,
};

struct StoredAttribute {
  AttributeField field;
  std::uint8_t coder = 0;  // AttributeCoder, or one this build does not know
  double step = 0;         // continuous: the quantization step (the finest, when adaptive)
  bool adaptive = false;   // continuous: tiles code within step * 2^k, k their own
  bool operator==(const StoredAttribute&) const = default;
};

inline constexpr std::uint8_t kAttributeBlobVersion = 1;
inline constexpr std::size_t kMaxStoredAttributes = 1024;
inline constexpr std::size_t kMaxAttributeNameBytes = 64;

// Throws InvalidArgument for a name too long or empty, a bad step, or too
// many attributes.
std::vector<std::uint8_t> serialize_attribute_blob(const std::vector<StoredAttribute>& attributes);
// Throws Truncated, Corrupted, VersionUnsupported naming `name` and the
// byte offset.
std::vector<StoredAttribute> parse_attribute_blob(std::span<const std::uint8_t> bytes,
                                                  const std::string& name);

inline constexpr std::uint8_t kMaxStepExponent = 40;

struct AttributeStream {
  std::size_t attribute = 0;  // index in the blob
  std::uint8_t step_exponent = 0;
  std::span<const std::uint8_t> bytes;
};

struct CodedAttributeStream {
  std::size_t attribute = 0;
  std::uint8_t step_exponent = 0;
  std::vector<std::uint8_t> bytes;
};

std::vector<std::uint8_t> encode_attribute_section(const std::vector<CodedAttributeStream>& streams);
// What the head of a section declares of one stream.
struct AttributeStreamEntry {
  std::size_t attribute = 0;
  std::uint8_t step_exponent = 0;
  std::uint32_t size = 0;
};

// The stream entries of a section of `section_size` bytes from its first
// bytes (`head`, at least the count and the entries), checked as
// parse_attribute_section checks them: what `sspc info` reads, not the
// streams.
std::vector<AttributeStreamEntry> parse_attribute_section_head(std::span<const std::uint8_t> head,
                                                               std::uint64_t section_size,
                                                               const std::vector<StoredAttribute>& attributes,
                                                               const std::string& context);

// The most bytes a section head takes: the count and 1024 entries.
inline constexpr std::size_t kMaxAttributeSectionHead = 2 + 7 * 1024;

// The streams of a section, over `bytes` (which must outlive them). Throws
// Truncated / Corrupted naming `context`; a step exponent above
// kMaxStepExponent, or not 0 for an attribute that is not adaptive, is
// Corrupted.
std::vector<AttributeStream> parse_attribute_section(std::span<const std::uint8_t> bytes,
                                                     const std::vector<StoredAttribute>& attributes,
                                                     const std::string& context);

}  // namespace sspc::io
