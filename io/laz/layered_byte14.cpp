// Byte14 (item versions 3 and 4), both directions: each extra byte is its
// own layer, coded as its difference (mod 256) from the last value.
#include "io/laz/layered_item_codecs.hpp"

namespace sspc::io::laz::layered {

ByteChannel::ByteChannel(const std::vector<std::uint8_t>& seed)
    : last(seed), models(seed.size(), ArithmeticSymbolModel(256)) {}

void ByteDecoder::start(const std::uint8_t* first, std::span<const Layer> layers,
                        std::uint32_t context) {
  layers_.clear();
  layers_.reserve(count_);
  for (std::size_t i = 0; i < count_; ++i) {
    layers_.push_back(open_layer(layers[i], selection_.extra_bytes));
  }
  channels_.start(context, std::vector<std::uint8_t>(first, first + count_));
}

int ByteDecoder::overran_layer() const {
  for (std::size_t i = 0; i < count_; ++i) {
    if (layers_[i] && layers_[i]->overran()) return static_cast<int>(i);
  }
  return -1;
}

void ByteDecoder::decode(std::uint8_t* record, std::uint32_t context) {
  ByteChannel* models;
  ByteChannel* last;
  channels_.follow(context, models, last);
  std::uint8_t* value = last->last.data();
  for (std::size_t i = 0; i < count_; ++i) {
    if (layers_[i]) {
      value[i] = static_cast<std::uint8_t>(value[i] + layers_[i]->decode_symbol(models->models[i]));
    }
    record[i] = value[i];
  }
}

void ByteEncoder::start(const std::uint8_t* first, std::uint32_t context) {
  changed_.assign(count_, false);
  channels_.start(context, std::vector<std::uint8_t>(first, first + count_));
}

void ByteEncoder::encode(const std::uint8_t* record, std::uint32_t context) {
  ByteChannel* models;
  ByteChannel* last;
  channels_.follow(context, models, last);
  std::uint8_t* value = last->last.data();
  for (std::size_t i = 0; i < count_; ++i) {
    const auto diff = static_cast<std::uint8_t>(record[i] - value[i]);
    layers_[i].encode_symbol(models->models[i], diff);
    if (diff != 0) {
      changed_[i] = true;
      value[i] = record[i];
    }
  }
}

void ByteEncoder::finish(std::vector<std::vector<std::uint8_t>>& layers) {
  for (std::size_t i = 0; i < count_; ++i) {
    std::vector<std::uint8_t> bytes = layers_[i].finish();
    if (!changed_[i]) bytes.clear();
    layers.push_back(std::move(bytes));
  }
}

}  // namespace sspc::io::laz::layered
