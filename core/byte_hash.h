// A 64-bit hash of a byte stream (file contents for resume keys, scenes/job_inputs.h), fed in
// pieces of any size: eight bytes at a time through MurmurHash3's finaliser (core/hash.h).
#pragma once
#include <cstddef>
#include <cstdint>
#include <cstring>

#include "core/hash.h"

namespace blanch {

/// A 64-bit hash of a byte stream fed in pieces (eight bytes at a time through mix_bits, the
/// length in the last word): the same for any split of the stream. Not cryptographic: it
/// tells an edited file from the one recorded, not a forged one.
class ByteHash {
  public:
    void update(const void* data, size_t n) {
        const unsigned char* p = static_cast<const unsigned char*>(data);
        length_ += n;
        while (n > 0) {
            size_t take = n < 8 - held_ ? n : 8 - held_;
            std::memcpy(word_ + held_, p, take);
            held_ += take, p += take, n -= take;
            if (held_ == 8) {
                uint64_t w;
                std::memcpy(&w, word_, 8);
                h_ = mix_bits(h_ ^ w) + 0x9e3779b97f4a7c15ULL;
                held_ = 0;
            }
        }
    }
    uint64_t value() const {
        uint64_t tail = 0;
        std::memcpy(&tail, word_, held_);
        return mix_bits(h_ ^ tail ^ (uint64_t(length_) << 56) ^ (uint64_t(length_) >> 8));
    }

  private:
    uint64_t h_ = 0x9e3779b97f4a7c15ULL;
    unsigned char word_[8] = {};
    size_t held_ = 0;
    uint64_t length_ = 0;
};

}  // namespace blanch
