#include "streaming/rank_parts.hpp"

#include <algorithm>
#include <filesystem>

#include "error/error.hpp"
#include "io/point_reader.hpp"

namespace sspc::streaming {

namespace {

constexpr std::size_t kBlockPoints = std::size_t{1} << 16;

// The decoder's writer for rank 0's own run: writes go through, commit()
// waits for the parts.
class RunWriter final : public io::PointWriter {
 public:
  explicit RunWriter(std::shared_ptr<io::PointWriter> output) : output_(std::move(output)) {}
  void write(const io::PointBlock& block) override { output_->write(block); }
  void commit() override {}
  std::uint64_t points_written() const override { return output_->points_written(); }
  const std::string& path() const override { return output_->path(); }
  std::vector<std::string> notes() const override { return output_->notes(); }

 private:
  std::shared_ptr<io::PointWriter> output_;
};

}  // namespace

io::PointWriterOptions rank_part_options(const io::PointWriterOptions& final) {
  for (const io::AttributeField& f : final.attributes)
    if (f.type == io::ScalarType::U64 || f.type == io::ScalarType::I64)
      throw Error(ErrorCode::InvalidArgument,
                  "attribute " + f.name + " is a 64-bit integer, which the ranks' parts cannot carry exactly: "
                  "give --split for one file per rank");
  io::PointWriterOptions part;
  part.format = io::PointFormat::Ply;
  part.double_precision = true;
  part.write_normals = final.write_normals;
  part.attributes = final.attributes;
  return part;
}

std::string rank_part_path(const std::string& directory, int rank) {
  return (std::filesystem::path(directory) / ("part-" + std::to_string(rank) + ".ply")).string();
}

std::unique_ptr<io::PointWriter> OrderedOutput::open(const std::string& path,
                                                     const io::PointWriterOptions& options) {
  io::PointWriterOptions own = options;
  if (options.metadata) {
    metadata_ = *options.metadata;
    own.metadata = &*metadata_;
  }
  attributes_ = own.attributes;
  output_ = io::open_point_writer(path, own);
  return std::make_unique<RunWriter>(output_);
}

std::uint64_t OrderedOutput::finish(const std::vector<std::string>& parts, const ProgressSink& progress) {
  if (!output_) throw Error(ErrorCode::Internal, "ordered output: finished before it was opened");
  std::uint64_t appended = 0;
  io::PointBlock block;
  for (std::size_t k = 0; k < parts.size(); ++k) {
    if (!std::filesystem::exists(parts[k])) continue;  // a rank with no tiles
    const std::unique_ptr<io::PointReader> part = io::open_point_reader(parts[k]);
    check_part_fields(parts[k], part->attribute_fields());
    while (part->read(block, kBlockPoints) > 0) {
      write_as_output(block);
      appended += block.size();
    }
    if (progress) progress(progress_of("merging", k + 1, parts.size(), appended, 0));
  }
  output_->commit();
  return appended;
}

// A PLY part gives its attributes back under their names and types; what
// it cannot say (which are categorical) is the output's.
void OrderedOutput::check_part_fields(const std::string& part, const std::vector<io::AttributeField>& fields) const {
  bool same = fields.size() == attributes_.size();
  for (std::size_t i = 0; same && i < fields.size(); ++i)
    same = fields[i].name == attributes_[i].name && fields[i].type == attributes_[i].type;
  if (!same) throw Error(ErrorCode::Corrupted, part + ": its attributes are not the output's");
}

void OrderedOutput::write_as_output(io::PointBlock& block) {
  if (block.attributes.fields() == attributes_) {
    output_->write(block);
    return;
  }
  relabelled_.xyz.swap(block.xyz);
  relabelled_.normals.swap(block.normals);
  relabelled_.set_attribute_fields(attributes_);
  relabelled_.attributes.resize(relabelled_.size());
  for (std::size_t i = 0; i < attributes_.size(); ++i) {
    const auto from = block.attributes.column(i);
    std::copy(from.begin(), from.end(), relabelled_.attributes.column(i).begin());
  }
  output_->write(relabelled_);
  relabelled_.xyz.swap(block.xyz);
  relabelled_.normals.swap(block.normals);
}

std::uint64_t OrderedOutput::points_written() const { return output_ ? output_->points_written() : 0; }

}  // namespace sspc::streaming
