#include "engine/coding/zstd_stream.hpp"

#include <memory>
#include <string>

#include <zstd.h>

#include "error/error.hpp"

namespace sspc::engine {
namespace {

struct DctxDeleter {
  void operator()(ZSTD_DCtx* dctx) const { ZSTD_freeDCtx(dctx); }
};

[[noreturn]] void corrupted(const char* context, const std::string& what) {
  throw Error(ErrorCode::Corrupted, std::string(context) + ": zstd frame " + what);
}

}  // namespace

std::vector<std::uint8_t> zstd_compress(std::span<const std::uint8_t> bytes,
                                        int level) {
  if (level < ZSTD_minCLevel() || level > ZSTD_maxCLevel()) {
    throw Error(ErrorCode::InvalidArgument,
                "zstd level " + std::to_string(level) + " is outside [" +
                    std::to_string(ZSTD_minCLevel()) + ", " +
                    std::to_string(ZSTD_maxCLevel()) + "]");
  }
  std::vector<std::uint8_t> out(ZSTD_compressBound(bytes.size()));
  const std::size_t written =
      ZSTD_compress(out.data(), out.size(), bytes.data(), bytes.size(), level);
  if (ZSTD_isError(written)) {
    throw Error(ErrorCode::Internal,
                std::string("zstd compression failed: ") + ZSTD_getErrorName(written));
  }
  out.resize(written);
  return out;
}

std::vector<std::uint8_t> zstd_decompress(std::span<const std::uint8_t> frame,
                                          std::size_t max_size,
                                          const char* context) {
  const std::size_t frame_size =
      ZSTD_findFrameCompressedSize(frame.data(), frame.size());
  if (ZSTD_isError(frame_size)) {
    corrupted(context, std::string("of ") + std::to_string(frame.size()) +
                           " bytes is unreadable: " + ZSTD_getErrorName(frame_size));
  }
  if (frame_size != frame.size()) {
    corrupted(context, "ends at byte " + std::to_string(frame_size) + " of " +
                           std::to_string(frame.size()));
  }
  const unsigned long long declared =
      ZSTD_getFrameContentSize(frame.data(), frame.size());
  if (declared == ZSTD_CONTENTSIZE_UNKNOWN) {
    corrupted(context, "does not declare its content size");
  }
  if (declared == ZSTD_CONTENTSIZE_ERROR) {
    corrupted(context, "has an unreadable header");
  }
  if (declared > max_size) {
    throw Error(ErrorCode::LimitExceeded,
                std::string(context) + ": zstd frame declares " +
                    std::to_string(declared) + " bytes, over the limit of " +
                    std::to_string(max_size));
  }
  std::vector<std::uint8_t> out(static_cast<std::size_t>(declared));
  const std::unique_ptr<ZSTD_DCtx, DctxDeleter> dctx(ZSTD_createDCtx());
  if (!dctx) throw Error(ErrorCode::Internal, "zstd: cannot create a decompression context");
  const std::size_t produced = ZSTD_decompressDCtx(
      dctx.get(), out.data(), out.size(), frame.data(), frame.size());
  if (ZSTD_isError(produced)) {
    corrupted(context, std::string("does not decode: ") + ZSTD_getErrorName(produced));
  }
  if (produced != out.size()) {
    corrupted(context, "decodes to " + std::to_string(produced) +
                           " bytes instead of the declared " +
                           std::to_string(out.size()));
  }
  return out;
}

}  // namespace sspc::engine
