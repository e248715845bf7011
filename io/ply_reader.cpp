#include "io/ply_reader.hpp"

#include <algorithm>
#include <optional>

#include "error/error.hpp"
#include "io/byte_source.hpp"
#include "io/counted_point_reader.hpp"
#include "io/ply_header.hpp"
#include "io/ply_vertex_decoder.hpp"
#include "io/sequential_reader.hpp"
#include "io/text_lines.hpp"

namespace sspc::io {

namespace {

bool is_geometry_name(const std::string& name) {
  for (const char* g : {"x", "y", "z", "nx", "ny", "nz"}) {
    if (name == g) return true;
  }
  return false;
}

}  // namespace

VertexFields find_vertex_fields(const PlyElement& vertex, const std::string& name) {
  const auto find = [&](const char* wanted) -> std::optional<std::size_t> {
    for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
      const PlyProperty& p = vertex.properties[i];
      if (p.name == wanted && !p.is_list) return i;
    }
    return std::nullopt;
  };
  VertexFields fields;
  // parse_ply_header guarantees scalar x, y and z.
  fields.property[0] = *find("x");
  fields.property[1] = *find("y");
  fields.property[2] = *find("z");
  const auto nx = find("nx"), ny = find("ny"), nz = find("nz");
  if (nx && ny && nz) {
    fields.has_normals = true;
    fields.property[3] = *nx;
    fields.property[4] = *ny;
    fields.property[5] = *nz;
  }
  for (std::size_t i = 0; i < vertex.properties.size(); ++i) {
    const PlyProperty& p = vertex.properties[i];
    if (p.is_list) {
      fields.dropped.push_back("vertex property '" + p.name + "' (a list)");
      continue;
    }
    if (is_geometry_name(p.name)) {
      const auto taken = fields.property.begin() + (fields.has_normals ? 6 : 3);
      if (std::find(fields.property.begin(), taken, i) == taken) {
        fields.dropped.push_back("vertex property '" + p.name + "' (" +
                                 (fields.has_normals ? "a second one"
                                                     : "normals need all of nx, ny and nz") +
                                 ")");
      }
      continue;
    }
    AttributeField field = make_attribute_field(p.name, ply_scalar_type(p.type));
    for (std::size_t j = 0; j < fields.attributes.size(); ++j) {
      if (fields.attributes[j].name != field.name) continue;
      throw Error(ErrorCode::Corrupted,
                  name + ": vertex properties '" +
                      vertex.properties[fields.attribute_property[j]].name + "' and '" +
                      p.name + "' are both the attribute \"" + field.name + "\"");
    }
    fields.attribute_property.push_back(i);
    fields.attributes.push_back(std::move(field));
  }
  return fields;
}

std::string vertex_position(const SequentialReader& in, std::uint64_t index) {
  return in.name() + ": vertex " + std::to_string(index);
}

namespace {

// Fewest bytes a record can take: binary, its fixed part; ascii, one digit
// and one separator per property.
std::uint64_t min_record_bytes(const PlyElement& element, PlyFormat format) {
  if (format != PlyFormat::Ascii) return element.min_binary_record_size();
  return 2 * static_cast<std::uint64_t>(element.properties.size());
}

// Rejects declared counts that cannot fit in the bytes after the header, so
// that nothing is ever sized from an absurd count.
void check_counts_fit(const PlyHeader& header, const std::string& name,
                      std::uint64_t available) {
  // The last ascii record may lack its final newline.
  std::uint64_t budget =
      header.format == PlyFormat::Ascii ? available + 1 : available;
  for (std::size_t e = 0; e <= header.vertex_element; ++e) {
    const PlyElement& element = header.elements[e];
    const std::uint64_t size = min_record_bytes(element, header.format);
    if (size == 0) continue;
    if (element.count > budget / size) {
      throw Error(ErrorCode::Truncated,
                  name + ": byte offset " + std::to_string(header.data_offset) +
                      ": element " + element.name + " declares " +
                      std::to_string(element.count) +
                      " records of at least " + std::to_string(size) +
                      " bytes, but the file holds at most " +
                      std::to_string(budget / size) + " of them");
    }
    budget -= element.count * size;
  }
}

class PlyPointReader final : public CountedPointReader {
 public:
  explicit PlyPointReader(std::shared_ptr<const ByteSource> source)
      : CountedPointReader(PointFormat::Ply),
        source_(source),
        in_(std::move(source)),
        header_(parse_ply_header(in_)) {
    check_counts_fit(header_, in_.name(), in_.remaining());
    const bool big = header_.format == PlyFormat::BinaryBigEndian;
    for (std::size_t e = 0; e < header_.vertex_element; ++e) {
      if (header_.format == PlyFormat::Ascii) {
        skip_ascii_element(in_, header_.elements[e]);
      } else {
        skip_binary_element(in_, header_.elements[e], big);
      }
    }
    const PlyElement& vertex = header_.elements[header_.vertex_element];
    fields_ = find_vertex_fields(vertex, in_.name());
    set_points(vertex.count, fields_.has_normals);
    set_attributes(fields_.attributes);
    vertex_start_ = in_.position();
    decoder_ = header_.format == PlyFormat::Ascii
                   ? make_ascii_vertex_decoder(header_, fields_)
                   : make_binary_vertex_decoder(header_, fields_);
  }

  const std::string& path() const override { return in_.name(); }
  std::vector<std::string> dropped_fields() const override { return fields_.dropped; }
  // Binary records of a fixed size can be found by their index.
  std::uint64_t start_step() const override {
    const PlyElement& vertex = header_.elements[header_.vertex_element];
    return header_.format != PlyFormat::Ascii && !vertex.has_lists() ? 1 : 0;
  }
  // Ascii vertex lines that end the file (the elements after them hold no
  // record) are cut by bytes: a line is a record, with lists or not.
  std::uint64_t text_bytes() const override {
    if (header_.format != PlyFormat::Ascii) return 0;
    for (std::size_t e = header_.vertex_element + 1; e < header_.elements.size(); ++e)
      if (header_.elements[e].count > 0) return 0;
    return source_->size() - vertex_start_;
  }
  std::optional<DeclaredLines> declared_lines() const override {
    if (text_bytes() == 0) return std::nullopt;
    return DeclaredLines{header_.elements[header_.vertex_element].count, kVertexNoun};
  }
  bool float_coordinates() const override {
    const PlyElement& vertex = header_.elements[header_.vertex_element];
    for (int a = 0; a < 3; ++a)
      if (vertex.properties[fields_.property[a]].type != PlyType::Float32) return false;
    return true;
  }

 private:
  std::size_t decode(std::uint64_t first, std::size_t n, double* xyz,
                     float* normals, AttributeTable& attributes) override {
    return decoder_->decode(in_, first, n, xyz, normals, attributes);
  }

  // A share of the vertex lines: the file ends, for this reader, where
  // they do.
  void keep_lines(std::uint64_t first, std::uint64_t last) override {
    const LineSpan span = lines_starting_in(*source_, vertex_start_, first, last);
    in_ = SequentialReader(source_prefix(source_, span.end));
    in_.seek(span.begin);
    decoder_->read_to_end_of_lines();
  }

  void move_to(std::uint64_t record) override {
    in_.seek(vertex_start_ + record * header_.elements[header_.vertex_element].min_binary_record_size());
  }

  std::shared_ptr<const ByteSource> source_;  // the whole file
  SequentialReader in_;
  PlyHeader header_;
  std::uint64_t vertex_start_ = 0;  // byte offset of the first vertex record
  VertexFields fields_;
  std::unique_ptr<VertexDecoder> decoder_;
};

}  // namespace

std::unique_ptr<PointReader> open_ply_reader(const std::string& path) {
  return std::make_unique<PlyPointReader>(open_file_source(path));
}

std::unique_ptr<PointReader> open_ply_reader_from_bytes(
    std::vector<std::uint8_t> bytes, std::string name) {
  return std::make_unique<PlyPointReader>(
      memory_source(std::move(bytes), std::move(name)));
}

}  // namespace sspc::io
