#include "io/laz/laz_items.hpp"

namespace sspc::io::laz {

std::string ChunkContext::describe() const {
  return file + ": chunk " + std::to_string(chunk) + " (byte offset " + std::to_string(offset) +
         ")";
}

}  // namespace sspc::io::laz
