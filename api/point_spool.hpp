#pragma once
// Points in memory as a file the out-of-core compressor can read (it reads
// its input three times, and from files): a binary PLY of doubles (floats
// when every coordinate is one exactly) with the attributes in their own
// types, written a block at a time straight from the caller's arrays, in a
// scratch directory that goes away with the spool.
#include <string>

#include "sspc/points.hpp"
#include "streaming/scratch_dir.hpp"

namespace sspc::api {

class PointSpool {
 public:
  // Throws InvalidArgument for a view without coordinates or with an
  // attribute without values, Io when the file cannot be written.
  PointSpool(const PointsView& points, const std::string& parent);

  const std::string& path() const { return path_; }
  // A name for other files of the same job, in the same directory.
  std::string file(const std::string& name) const { return dir_.path() + "/" + name; }

 private:
  streaming::ScratchDir dir_;
  std::string path_;
};

}  // namespace sspc::api
