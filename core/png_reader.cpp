// A strict decoder for the PNGs blanch's photos come in: non-interlaced, bit depth 8 or 16,
// colour type 0 (grey), 2 (RGB), 4 (grey+alpha) or 6 (RGBA), following the PNG specification
// (ISO/IEC 15948): signature, chunks with their CRC-32, IHDR first, consecutive IDATs holding
// one zlib stream, IEND last; the per-row filters None, Sub, Up, Average and Paeth.
//
// Why: decoding the example photos through OpenImageIO's libpng reader spent most of
// `blanch fit` in zlib's inflate (docs/performance.md, "Fitting"). libdeflate inflates the
// whole stream in one call, several times faster, and the filters are undone here with SSE2
// a pixel at a time. What this does not model it declines (nullopt) so that the caller falls
// back on OpenImageIO: interlacing, palettes, bit depths below 8, tRNS transparency (which
// OIIO turns into an alpha channel), files that are not PNGs. A declined PNG is still checked
// whole (chunks, CRCs, its inflated size and filter bytes) so that a cut or corrupt one is an
// InputError here and never reaches libpng, which prints raw "libpng error:" lines; an
// unknown critical chunk is refused (as libpng would).
// Ancillary chunks (gAMA, sRGB, iCCP, text, ...) are checked and skipped: OIIO's read_image
// returns the stored samples whatever they say.
#include "core/png_reader.h"

#include <libdeflate.h>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <memory>
#include <type_traits>
#include <utility>

#include "core/error.h"

namespace blanch {

namespace {

constexpr uint8_t kSignature[8] = {137, 'P', 'N', 'G', '\r', '\n', 26, '\n'};

uint32_t be32(const uint8_t* p) {
    return uint32_t(p[0]) << 24 | uint32_t(p[1]) << 16 | uint32_t(p[2]) << 8 | uint32_t(p[3]);
}

[[noreturn]] void corrupt(const std::string& path, const std::string& what) {
    throw InputError(path, "corrupt PNG: " + what);
}
[[noreturn]] void truncated(const std::string& path, const std::string& what) {
    throw InputError(path, "truncated PNG: " + what);
}

// The whole file in one read if it starts with the PNG signature; nullopt if it cannot be
// opened or is something else (OpenImageIO then says what is wrong with it).
std::optional<std::vector<uint8_t>> read_if_png(const std::string& path) {
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> f(std::fopen(path.c_str(), "rb"), &std::fclose);
    if (!f) return std::nullopt;
    uint8_t sig[8];
    if (std::fread(sig, 1, 8, f.get()) != 8 || std::memcmp(sig, kSignature, 8) != 0)
        return std::nullopt;
    if (std::fseek(f.get(), 0, SEEK_END) != 0) return std::nullopt;
    const long size = std::ftell(f.get());
    if (size < 8 || std::fseek(f.get(), 8, SEEK_SET) != 0) return std::nullopt;
    std::vector<uint8_t> bytes(static_cast<size_t>(size));
    std::memcpy(bytes.data(), sig, 8);
    if (std::fread(bytes.data() + 8, 1, bytes.size() - 8, f.get()) != bytes.size() - 8)
        throw InputError(path, "cannot read PNG: read failed");
    return bytes;
}

struct Header {
    uint32_t width = 0, height = 0;
    int bits = 0, colour = 0, interlace = 0;
    int channels() const { return colour == 0 ? 1 : colour == 2 ? 3 : colour == 4 ? 2 : 4; }
};

// Parses IHDR; false when the image is valid but not one this decoder handles.
bool parse_header(const std::string& path, const uint8_t* data, uint32_t len, Header* h) {
    if (len != 13) corrupt(path, "IHDR chunk is " + std::to_string(len) + " bytes, not 13");
    h->width = be32(data);
    h->height = be32(data + 4);
    h->bits = data[8];
    h->colour = data[9];
    h->interlace = data[12];
    const uint32_t max_size = 0x7fffffffu;
    if (h->width == 0 || h->height == 0 || h->width > max_size || h->height > max_size)
        corrupt(path, "bad image size in IHDR");
    if (data[10] != 0 || data[11] != 0 || h->interlace > 1)
        corrupt(path, "unknown compression, filter or interlace method in IHDR");
    const int c = h->colour, b = h->bits;
    const bool valid = (c == 0 && (b == 1 || b == 2 || b == 4 || b == 8 || b == 16)) ||
                       (c == 3 && (b == 1 || b == 2 || b == 4 || b == 8)) ||
                       ((c == 2 || c == 4 || c == 6) && (b == 8 || b == 16));
    if (!valid)
        corrupt(path, "bit depth " + std::to_string(b) + " with colour type " + std::to_string(c) +
                          " in IHDR");
    return c != 3 && b >= 8 && h->interlace == 0;
}

struct Chunk {
    std::string name;
    const uint8_t* data;
    uint32_t len;
};

// The chunk at byte `pos` of the file's `end` bytes, with its length, type and CRC checked.
Chunk read_chunk(const std::string& path, const uint8_t* base, size_t end, size_t pos) {
    if (end - pos < 12) truncated(path, "the file ends before the IEND chunk");
    const uint32_t len = be32(base + pos);
    const uint8_t* type = base + pos + 4;
    const std::string at = " at byte " + std::to_string(pos);
    for (int i = 0; i < 4; ++i)
        if (!((type[i] >= 'A' && type[i] <= 'Z') || (type[i] >= 'a' && type[i] <= 'z')))
            corrupt(path, "bad chunk type" + at);
    Chunk c{std::string(reinterpret_cast<const char*>(type), 4), type + 4, len};
    if (len > 0x7fffffffu) corrupt(path, "bad length of the " + c.name + " chunk" + at);
    if (len > end - pos - 12) truncated(path, "the file ends inside the " + c.name + " chunk" + at);
    if (libdeflate_crc32(0, type, size_t(len) + 4) != be32(c.data + len))
        corrupt(path, "bad CRC in the " + c.name + " chunk" + at);
    return c;
}

// Walks the chunks after the signature to IEND, checking every one, and gathers the IDAT
// payloads at the front of the first IDAT's place in `file` (each moves down over chunks
// already read). Sets *idat to the gathered stream's [begin, end); false when the file is one
// to leave to OIIO (but whole: every chunk was still checked).
bool gather_chunks(const std::string& path, std::vector<uint8_t>& file, Header* h,
                   std::pair<size_t, size_t>* idat) {
    uint8_t* const base = file.data();
    size_t pos = 8, out = 0;
    bool seen_idat = false, idat_done = false, seen_plte = false, ours = true;
    for (int index = 0;; ++index) {
        const Chunk c = read_chunk(path, base, file.size(), pos);
        if ((index == 0) != (c.name == "IHDR"))
            corrupt(path, index == 0 ? "the first chunk is not IHDR" : "a second IHDR chunk");
        if (c.name == "IHDR") {
            ours = parse_header(path, c.data, c.len, h);
        } else if (c.name == "IDAT") {
            if (idat_done) corrupt(path, "IDAT chunks are not consecutive");
            if (h->colour == 3 && !seen_plte) corrupt(path, "no PLTE chunk before IDAT");
            if (!seen_idat) idat->first = out = pos;
            seen_idat = true;
            std::memmove(base + out, c.data, c.len);
            out += c.len;
        } else if (c.name == "IEND") {
            break;
        } else if (c.name == "PLTE") {
            if (c.len == 0 || c.len % 3 != 0 || c.len > 3 * 256)
                corrupt(path, "PLTE chunk of " + std::to_string(c.len) + " bytes");
            seen_plte = true;
        } else if (c.name == "tRNS") {
            ours = false;  // OIIO turns it into an alpha channel
        } else if (!(c.name[0] & 0x20)) {
            corrupt(path, "unknown critical chunk " + c.name);  // libpng refuses it too
        }
        idat_done = seen_idat && c.name != "IDAT";
        pos += size_t(c.len) + 12;
    }
    if (!seen_idat) corrupt(path, "no IDAT chunk");
    idat->second = out;
    return ours;
}

// ---- Undoing the filters (PNG specification, section 9), on one row in place. ----------
// `row` holds n filtered bytes, `prior` the row above already unfiltered (zeros for the
// first row); bpp is the bytes per complete pixel. Bytes wrap modulo 256.

#if defined(__SSE2__)

// N = 1, 2, 4 or 8 bytes as one move between memory and the low bytes of a word.
template <int N>
using Word = std::conditional_t<
    N == 1, uint8_t,
    std::conditional_t<N == 2, uint16_t, std::conditional_t<N == 4, uint32_t, uint64_t>>>;
template <int N>
uint64_t load_word(const uint8_t* p) {
    Word<N> v;
    std::memcpy(&v, p, N);
    return v;
}
template <int N>
void store_word(uint8_t* p, uint64_t v) {
    const Word<N> w = Word<N>(v);
    std::memcpy(p, &w, N);
}

// One pixel of BPP <= 8 bytes in the low bytes of a register (x86 is little-endian), and
// back, in at most two whole moves: copying it through a zeroed stack word instead stalls
// every pixel on store-to-load forwarding, which made unfiltering slower than inflating.
template <int BPP>
constexpr int kHead = BPP == 3   ? 2
                      : BPP == 6 ? 4
                                 : BPP;
template <int BPP>
__m128i load_pixel(const uint8_t* p) {
    uint64_t v = load_word<kHead<BPP>>(p);
    if constexpr (kHead<BPP> != BPP)
        v |= load_word<BPP - kHead<BPP>>(p + kHead<BPP>) << (8 * kHead<BPP>);
    return _mm_cvtsi64_si128(int64_t(v));
}
template <int BPP>
void store_pixel(uint8_t* p, __m128i v) {
    const uint64_t x = uint64_t(_mm_cvtsi128_si64(v));
    store_word<kHead<BPP>>(p, x);
    if constexpr (kHead<BPP> != BPP)
        store_word<BPP - kHead<BPP>>(p + kHead<BPP>, x >> (8 * kHead<BPP>));
}

template <int BPP>
void unfilter_sub(uint8_t* row, size_t n) {
    __m128i a = _mm_setzero_si128();
    for (size_t i = 0; i < n; i += BPP) {
        a = _mm_add_epi8(a, load_pixel<BPP>(row + i));
        store_pixel<BPP>(row + i, a);
    }
}

void unfilter_up(uint8_t* row, const uint8_t* prior, size_t n) {
    size_t i = 0;
    for (; i + 16 <= n; i += 16) {
        const __m128i x = _mm_loadu_si128(reinterpret_cast<const __m128i*>(row + i));
        const __m128i b = _mm_loadu_si128(reinterpret_cast<const __m128i*>(prior + i));
        _mm_storeu_si128(reinterpret_cast<__m128i*>(row + i), _mm_add_epi8(x, b));
    }
    for (; i < n; ++i) row[i] = uint8_t(row[i] + prior[i]);
}

template <int BPP>
void unfilter_average(uint8_t* row, const uint8_t* prior, size_t n) {
    const __m128i one = _mm_set1_epi8(1);
    __m128i a = _mm_setzero_si128();
    for (size_t i = 0; i < n; i += BPP) {
        const __m128i b = load_pixel<BPP>(prior + i);
        // floor((a + b) / 2): SSE2's average rounds up, so take back the odd sums' half.
        const __m128i mean =
            _mm_sub_epi8(_mm_avg_epu8(a, b), _mm_and_si128(_mm_xor_si128(a, b), one));
        a = _mm_add_epi8(load_pixel<BPP>(row + i), mean);
        store_pixel<BPP>(row + i, a);
    }
}

// |v| for 16-bit lanes (SSE2 has no pabsw).
__m128i abs16(__m128i v) {
    return _mm_max_epi16(v, _mm_sub_epi16(_mm_setzero_si128(), v));
}

// Paeth, all channels of a pixel at once in 16-bit lanes: with p = a + b − c, the spec's
// distances are |p − a| = |b − c|, |p − b| = |a − c| and |p − c| = |(a − c) + (b − c)|;
// the predictor is a if its distance is the least, else b if no farther than c, else c.
// The loop is a chain through a (the pixel just decoded), so it stays in 16-bit lanes.
template <int BPP>
void unfilter_paeth(uint8_t* row, const uint8_t* prior, size_t n) {
    const __m128i zero = _mm_setzero_si128();
    const __m128i low_byte = _mm_set1_epi16(0xff);
    __m128i a = zero, c = zero;
    for (size_t i = 0; i < n; i += BPP) {
        const __m128i b = _mm_unpacklo_epi8(load_pixel<BPP>(prior + i), zero);
        const __m128i x = _mm_unpacklo_epi8(load_pixel<BPP>(row + i), zero);
        const __m128i bc = _mm_sub_epi16(b, c), ac = _mm_sub_epi16(a, c);
        const __m128i pa = abs16(bc), pb = abs16(ac), pc = abs16(_mm_add_epi16(bc, ac));
        const __m128i not_a = _mm_or_si128(_mm_cmpgt_epi16(pa, pb), _mm_cmpgt_epi16(pa, pc));
        const __m128i c_not_b = _mm_cmpgt_epi16(pb, pc);
        const __m128i b_or_c =
            _mm_or_si128(_mm_and_si128(c_not_b, c), _mm_andnot_si128(c_not_b, b));
        const __m128i pred = _mm_or_si128(_mm_and_si128(not_a, b_or_c), _mm_andnot_si128(not_a, a));
        a = _mm_and_si128(_mm_add_epi16(x, pred), low_byte);
        c = b;
        store_pixel<BPP>(row + i, _mm_packus_epi16(a, a));
    }
}

template <int BPP>
void unfilter_row_bpp(int filter, uint8_t* row, const uint8_t* prior, size_t n) {
    if (filter == 1)
        unfilter_sub<BPP>(row, n);
    else if (filter == 2)
        unfilter_up(row, prior, n);
    else if (filter == 3)
        unfilter_average<BPP>(row, prior, n);
    else if (filter == 4)
        unfilter_paeth<BPP>(row, prior, n);
    // 0: None, nothing to undo
}

void unfilter_row(int filter, uint8_t* row, const uint8_t* prior, size_t n, int bpp) {
    using Unfilter = void (*)(int, uint8_t*, const uint8_t*, size_t);
    // The pixel sizes of 8- and 16-bit grey, grey+alpha, RGB and RGBA.
    static constexpr Unfilter kByBpp[9] = {nullptr,
                                           unfilter_row_bpp<1>,
                                           unfilter_row_bpp<2>,
                                           unfilter_row_bpp<3>,
                                           unfilter_row_bpp<4>,
                                           nullptr,
                                           unfilter_row_bpp<6>,
                                           nullptr,
                                           unfilter_row_bpp<8>};
    kByBpp[bpp](filter, row, prior, n);
}

#else  // no SSE2: the spec's byte-wise definitions

int paeth_predictor(int a, int b, int c) {
    const int p = a + b - c, pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
    return pa <= pb && pa <= pc ? a : pb <= pc ? b : c;
}

void unfilter_row(int filter, uint8_t* row, const uint8_t* prior, size_t n, int bpp) {
    for (size_t i = 0; i < n; ++i) {
        const int a = i >= size_t(bpp) ? row[i - bpp] : 0, b = prior[i];
        const int c = i >= size_t(bpp) ? prior[i - bpp] : 0;
        const int pred = filter == 1   ? a
                         : filter == 2 ? b
                         : filter == 3 ? (a + b) / 2
                         : filter == 4 ? paeth_predictor(a, b, c)
                                       : 0;
        row[i] = uint8_t(row[i] + pred);
    }
}

#endif

// Undoes every row's filter in place in `rows` (height rows of a filter byte + rowbytes),
// then packs the rows together at the front, dropping the filter bytes.
void unfilter_image(const std::string& path, uint8_t* rows, size_t height, size_t rowbytes,
                    int bpp) {
    const std::vector<uint8_t> zeros(rowbytes, 0);
    const size_t stride = rowbytes + 1;
    for (size_t y = 0; y < height; ++y) {
        uint8_t* row = rows + y * stride;
        if (row[0] > 4)
            corrupt(path, "unknown filter type " + std::to_string(row[0]) + " in row " +
                              std::to_string(y));
        unfilter_row(row[0], row + 1, y == 0 ? zeros.data() : row + 1 - stride, rowbytes, bpp);
    }
    for (size_t y = 0; y < height; ++y)  // each row moves down by y + 1 bytes: in order
        std::memmove(rows + y * rowbytes, rows + y * stride + 1, rowbytes);
}

// Inflates the zlib stream into `out`, which it must fill exactly.
void inflate_exactly(const std::string& path, const uint8_t* in, size_t in_size, uint8_t* out,
                     size_t out_size) {
    std::unique_ptr<libdeflate_decompressor, void (*)(libdeflate_decompressor*)> d(
        libdeflate_alloc_decompressor(), &libdeflate_free_decompressor);
    if (!d) throw std::bad_alloc();
    size_t got = 0;
    const libdeflate_result r =
        libdeflate_zlib_decompress(d.get(), in, in_size, out, out_size, &got);
    if (r == LIBDEFLATE_INSUFFICIENT_SPACE)
        corrupt(path,
                "the image data is longer than the image (" + std::to_string(out_size) + " bytes)");
    if (r != LIBDEFLATE_SUCCESS) corrupt(path, "bad zlib data in IDAT");
    if (got != out_size)
        truncated(path, "the image data ends after " + std::to_string(got) + " of " +
                            std::to_string(out_size) + " bytes");
}

// Decodes into `storage` (uint8_t or uint16_t elements, written through bytes), whose front
// then holds the samples in the file's byte order.
template <typename T>
void decode_into(const std::string& path, const uint8_t* idat, size_t idat_size, const Header& h,
                 std::vector<T>& storage) {
    const size_t bpp = size_t(h.channels()) * (h.bits / 8);
    const size_t rowbytes = size_t(h.width) * bpp, height = h.height;
    if (rowbytes + 1 > std::numeric_limits<size_t>::max() / 2 / height)
        corrupt(path, "image too large");
    const size_t filtered = height * (rowbytes + 1);
    // DEFLATE expands at most 1032:1, so a header promising far more than its IDATs could
    // hold is refused before allocating for it.
    if (filtered / 1032 > idat_size + 64)
        truncated(path, "the image data is far too short for a " + std::to_string(h.width) + "x" +
                            std::to_string(h.height) + " image");
    storage.resize((filtered + sizeof(T) - 1) / sizeof(T));
    uint8_t* bytes = reinterpret_cast<uint8_t*>(storage.data());
    inflate_exactly(path, idat, idat_size, bytes, filtered);
    unfilter_image(path, bytes, height, rowbytes, int(bpp));
    storage.resize(height * rowbytes / sizeof(T));
}

// For a PNG left to OIIO: its image data inflated to exactly the size the header implies
// (each Adam7 pass's rows when interlaced, PNG spec 8.2) and every row's filter byte checked,
// so that a cut or corrupt file is told here, as for the files decoded above, rather than by
// libpng, whose raw "libpng error:" lines OIIO lets through to stderr.
void check_image_data(const std::string& path, const uint8_t* idat, size_t idat_size,
                      const Header& h) {
    const uint64_t pixel_bits = uint64_t(h.colour == 3 ? 1 : h.channels()) * uint64_t(h.bits);
    const uint64_t full_rowbytes = (uint64_t(h.width) * pixel_bits + 7) / 8;
    if (full_rowbytes + 1 > std::numeric_limits<size_t>::max() / 4 / h.height)
        corrupt(path, "image too large");
    static const int x0[7] = {0, 4, 0, 2, 0, 1, 0}, y0[7] = {0, 0, 4, 0, 2, 0, 1};
    static const int dx[7] = {8, 8, 4, 4, 2, 2, 1}, dy[7] = {8, 8, 8, 4, 4, 2, 2};
    struct Pass {
        size_t rows = 0, rowbytes = 0;
    } passes[7];
    const int npass = h.interlace ? 7 : 1;
    size_t filtered = 0;  // at most ~2x the full image's: no overflow after the check above
    for (int p = 0; p < npass; ++p) {
        auto count = [&](uint32_t n, int start, int step) -> uint64_t {
            if (!h.interlace) return n;
            return n > uint32_t(start) ? (n - uint32_t(start) + uint32_t(step) - 1) / step : 0;
        };
        const uint64_t w = count(h.width, x0[p], dx[p]), rows = count(h.height, y0[p], dy[p]);
        if (w == 0 || rows == 0) continue;  // an empty pass has no rows, not even filter bytes
        passes[p] = {size_t(rows), size_t((w * pixel_bits + 7) / 8)};
        filtered += passes[p].rows * (passes[p].rowbytes + 1);
    }
    if (filtered / 1032 > idat_size + 64)  // DEFLATE expands at most 1032:1
        truncated(path, "the image data is far too short for a " + std::to_string(h.width) + "x" +
                            std::to_string(h.height) + " image");
    std::vector<uint8_t> raw(filtered);
    inflate_exactly(path, idat, idat_size, raw.data(), filtered);
    size_t at = 0;
    for (int p = 0; p < npass; ++p)
        for (size_t y = 0; y < passes[p].rows; ++y, at += passes[p].rowbytes + 1)
            if (raw[at] > 4)
                corrupt(path, "unknown filter type " + std::to_string(raw[at]) + " in row " +
                                  std::to_string(y) +
                                  (h.interlace ? " of pass " + std::to_string(p + 1) : ""));
}

// PNG stores 16-bit samples most significant byte first.
void to_native_order(std::vector<uint16_t>& v) {
    for (uint16_t& s : v) {
        const uint8_t* b = reinterpret_cast<const uint8_t*>(&s);
        s = uint16_t(b[0] << 8 | b[1]);
    }
}

}  // namespace

std::optional<PngImage> read_png_fast(const std::string& path) {
    std::optional<std::vector<uint8_t>> file = read_if_png(path);
    if (!file) return std::nullopt;
    return decode_png(std::move(*file), path);
}

std::optional<PngImage> decode_png(std::vector<uint8_t> file, const std::string& path) {
    if (file.size() < 8 || std::memcmp(file.data(), kSignature, 8) != 0) return std::nullopt;
    Header h;
    std::pair<size_t, size_t> idat;
    const bool ours = gather_chunks(path, file, &h, &idat);
    const uint8_t* stream = file.data() + idat.first;
    const size_t stream_size = idat.second - idat.first;
    if (!ours) {
        check_image_data(path, stream, stream_size, h);
        return std::nullopt;
    }
    PngImage img;
    img.width = int(h.width);
    img.height = int(h.height);
    img.channels = h.channels();
    img.bits = h.bits;
    if (h.bits == 8) {
        decode_into(path, stream, stream_size, h, img.u8);
    } else {
        decode_into(path, stream, stream_size, h, img.u16);
        to_native_order(img.u16);
    }
    return img;
}

}  // namespace blanch
