#include "io/attribute_selection.hpp"

#include <algorithm>

#include "error/error.hpp"

namespace sspc::io {
namespace {

class SelectedAttributeReader final : public FilteringReader {
 public:
  SelectedAttributeReader(std::unique_ptr<PointReader> inner, std::vector<std::size_t> kept)
      : FilteringReader(std::move(inner)), kept_(std::move(kept)) {
    for (std::size_t k : kept_) fields_.push_back(inner_->attribute_fields()[k]);
  }
  const std::vector<AttributeField>& attribute_fields() const override { return fields_; }

  std::size_t read(PointBlock& block, std::size_t max_points) override {
    const std::size_t n = inner_->read(scratch_, max_points);
    block.xyz.swap(scratch_.xyz);
    block.normals.swap(scratch_.normals);
    block.set_attribute_fields(fields_);
    block.attributes.resize(n);
    for (std::size_t i = 0; i < kept_.size(); ++i) {
      const auto from = scratch_.attributes.column(kept_[i]);
      std::copy(from.begin(), from.end(), block.attributes.column(i).begin());
    }
    return n;
  }

 private:
  std::vector<std::size_t> kept_;
  std::vector<AttributeField> fields_;
  PointBlock scratch_;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? std::string() : s.substr(b, e - b + 1);
}

}  // namespace

AttributeSelection parse_attribute_selection(const std::string& text) {
  const std::string t = trim(text);
  if (t == "all") return std::nullopt;
  if (t == "none") return std::vector<std::string>{};
  std::vector<std::string> names;
  std::size_t from = 0;
  while (from <= t.size()) {
    const std::size_t comma = std::min(t.find(',', from), t.size());
    const std::string name = trim(t.substr(from, comma - from));
    if (name.empty())
      throw Error(ErrorCode::InvalidArgument, "--attributes \"" + text + "\": an empty attribute name");
    if (name == "rgb") {
      for (const char* c : {"red", "green", "blue"}) names.emplace_back(c);
    } else {
      names.push_back(canonical_attribute_name(name));
    }
    from = comma + 1;
  }
  return names;
}

std::unique_ptr<PointReader> select_attributes(std::unique_ptr<PointReader> reader,
                                               const AttributeSelection& selection) {
  if (!selection) return reader;
  const std::vector<AttributeField>& fields = reader->attribute_fields();
  std::vector<std::size_t> kept;
  std::string missing;
  for (const std::string& name : *selection) {
    const auto at = std::find_if(fields.begin(), fields.end(), [&](const AttributeField& f) { return f.name == name; });
    if (at == fields.end()) {
      missing += (missing.empty() ? "" : ", ") + name;
    } else {
      kept.push_back(static_cast<std::size_t>(at - fields.begin()));
    }
  }
  if (!missing.empty()) {
    std::string has;
    for (const AttributeField& f : fields) has += (has.empty() ? "" : ", ") + f.name;
    throw Error(ErrorCode::InvalidArgument, reader->path() + ": no attribute " + missing + " (it has: " +
                                                (has.empty() ? std::string("none") : has) + ")");
  }
  std::sort(kept.begin(), kept.end());
  kept.erase(std::unique(kept.begin(), kept.end()), kept.end());
  if (kept.size() == fields.size()) return reader;
  return std::make_unique<SelectedAttributeReader>(std::move(reader), std::move(kept));
}

}  // namespace sspc::io
