// Checkpoint files of a render's state: writing, reading and validating (format in the header).
#include "renders/render_checkpoint.h"

#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <stdexcept>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/hash.h"
#include "renders/render_image.h"
#include "scenes/job_inputs.h"

namespace blanch {

namespace {

constexpr char kMagic[8] = {'B', 'L', 'A', 'N', 'C', 'H', 'C', 'K'};
constexpr uint32_t kFormat = 2;
constexpr size_t kMaxKeyBytes = 1 << 16;
constexpr size_t kFloatsPerPixel = 32;
constexpr size_t kPixelBytes = kFloatsPerPixel * 4 + 4;
// magic, format, key length | width, height, round, brightness, rays, invalid
constexpr size_t kPreambleBytes = 8 + 4 + 4;
constexpr size_t kSizesBytes = 4 * 4 + 8 * 2;
// The key fields that hold an input file's content hash: "input NAME".
const std::string kInputPrefix = "input ";

/// 64-bit hash of bytes, eight at a time (core/hash.h's mix).
uint64_t hash_bytes(const char* data, size_t n, uint64_t h = 0x9e3779b97f4a7c15ULL) {
    size_t i = 0;
    for (; i + 8 <= n; i += 8) {
        uint64_t w;
        std::memcpy(&w, data + i, 8);
        h = mix_bits(h ^ w) + 0x9e3779b97f4a7c15ULL;
    }
    uint64_t tail = 0;
    std::memcpy(&tail, data + i, n - i);
    return mix_bits(h ^ tail ^ (uint64_t(n) << 56));
}

std::string hex(uint64_t v) {
    char s[17];
    std::snprintf(s, sizeof s, "%016llx", static_cast<unsigned long long>(v));
    return s;
}

std::string num(double v) {
    char s[32];
    std::snprintf(s, sizeof s, "%.17g", v);
    return s;
}

// A pixel's floats in the file: L, L_even, the features, finger, id, the even features.
constexpr size_t kFeatureFloats = 12;

float* put_features(float* v, const FeatureSums& f) {
    const float fs[kFeatureFloats] = {f.albedo.x, f.albedo.y, f.albedo.z, f.shader.x,
                                      f.shader.y, f.shader.z, f.normal.x, f.normal.y,
                                      f.normal.z, f.depth,    f.alpha,    f.dq};
    return std::copy(fs, fs + kFeatureFloats, v);
}

const float* get_features(const float* v, FeatureSums& f) {
    f.albedo = {v[0], v[1], v[2]};
    f.shader = {v[3], v[4], v[5]};
    f.normal = {v[6], v[7], v[8]};
    f.depth = v[9];
    f.alpha = v[10];
    f.dq = v[11];
    return v + kFeatureFloats;
}

std::array<float, kFloatsPerPixel> pixel_floats(const PixelSums& p) {
    std::array<float, kFloatsPerPixel> a;
    float* v = a.data();
    for (float x : {p.L.x, p.L.y, p.L.z, p.L_even.x, p.L_even.y, p.L_even.z}) *v++ = x;
    v = put_features(v, p.features);
    *v++ = p.finger;
    *v++ = p.id;
    put_features(v, p.features_even);
    return a;
}

void set_pixel_floats(PixelSums& s, const float* v) {
    s.L = {v[0], v[1], v[2]};
    s.L_even = {v[3], v[4], v[5]};
    v = get_features(v + 6, s.features);
    s.finger = v[0];
    s.id = v[1];
    get_features(v + 2, s.features_even);
}

template <typename T>
void put(std::string& out, T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    out.append(b, sizeof(T));
}

template <typename T>
T get(const char*& p) {
    T v;
    std::memcpy(&v, p, sizeof(T));
    p += sizeof(T);
    return v;
}

std::string key_text(const CheckpointKey& key) {
    std::string t;
    for (const auto& [name, value] : key) t += name + "=" + value + "\n";
    return t;
}

CheckpointKey parse_key(const std::string& text) {
    CheckpointKey key;
    size_t at = 0;
    while (at < text.size()) {
        size_t nl = text.find('\n', at);
        if (nl == std::string::npos) nl = text.size();
        std::string line = text.substr(at, nl - at);
        size_t eq = line.find('=');
        if (eq == std::string::npos) throw std::invalid_argument("a key line has no '='");
        key.emplace_back(line.substr(0, eq), line.substr(eq + 1));
        at = nl + 1;
    }
    return key;
}

/// "name: A in the checkpoint, B now" for each field that differs; empty if none.
std::string key_differences(const CheckpointKey& stored, const CheckpointKey& expected) {
    std::string out;
    auto add = [&](const std::string& s) { out += (out.empty() ? "" : "; ") + s; };
    // Input files by name ("../models/default/eigen.exr changed"), the settings field by field.
    auto inputs = [](const CheckpointKey& k) {
        InputHashes h;
        for (const auto& [n, v] : k)
            if (n.rfind(kInputPrefix, 0) == 0) h.emplace_back(n.substr(kInputPrefix.size()), v);
        return h;
    };
    const std::string changed = input_changes(inputs(stored), inputs(expected));
    if (!changed.empty()) add(changed);
    auto find = [](const CheckpointKey& k, const std::string& name) -> const std::string* {
        for (const auto& [n, v] : k)
            if (n == name) return &v;
        return nullptr;
    };
    for (const auto& [name, value] : expected) {
        if (name.rfind(kInputPrefix, 0) == 0) continue;
        const std::string* s = find(stored, name);
        if (!s)
            add(name + ": none in the checkpoint, " + value + " now");
        else if (*s != value)
            add(name + ": " + *s + " in the checkpoint, " + value + " now");
    }
    for (const auto& [name, value] : stored)
        if (name.rfind(kInputPrefix, 0) != 0 && !find(expected, name))
            add(name + ": " + value + " in the checkpoint, none now");
    return out;
}

}  // namespace

CheckpointKey checkpoint_key(const Job& job, LightStrategy strategy) {
    const RenderSettings& rs = job.render;
    CheckpointKey key;
    const std::string doc = job.doc ? job.doc->dump() : std::string();
    key.emplace_back("job", hex(hash_bytes(doc.data(), doc.size())));
    // The content of every file the render reads (the glTF and its buffers, model folders,
    // textures, environment maps), one field each, so a changed input is named.
    for (const auto& [name, hash] : hash_job_inputs(job))
        key.emplace_back(kInputPrefix + name, hash);
    key.emplace_back("resolution", std::to_string(rs.width) + "x" + std::to_string(rs.height));
    key.emplace_back("spp", std::to_string(rs.spp));
    key.emplace_back("seed", std::to_string(rs.seed));
    key.emplace_back("max_depth", std::to_string(rs.max_depth));
    key.emplace_back("noise_threshold", num(rs.noise_threshold));
    key.emplace_back("min_spp", std::to_string(rs.min_spp));
    key.emplace_back("noise_metric", enum_name(kNoiseMetrics, rs.noise_metric));
    std::string forces;
    for (double f : job.forces_n) forces += (forces.empty() ? "" : ",") + num(f);
    key.emplace_back("forces_n", forces);
    key.emplace_back("mode", job.skin_mode_override.empty() ? "job" : job.skin_mode_override);
    key.emplace_back("strategy", std::to_string(int(strategy)));
    return key;
}

void check_render_state(const RenderState& st, const RenderSettings& rs) {
    auto fail = [](const std::string& what) { throw std::invalid_argument(what); };
    if (st.width != rs.width || st.height != rs.height)
        fail("its film is " + std::to_string(st.width) + "x" + std::to_string(st.height) +
             ", the render's " + std::to_string(rs.width) + "x" + std::to_string(rs.height));
    const size_t n = size_t(rs.width) * size_t(rs.height);
    if (st.sums.size() != n || st.active.size() != n) fail("its pixel count does not match");
    const std::vector<int> ends = round_ends(rs.spp, true, rs.min_spp);
    if (st.round < 0 || size_t(st.round) >= ends.size())
        fail("round " + std::to_string(st.round) + " is not one of the render's " +
             std::to_string(ends.size()));
    if (!std::isfinite(st.brightness) || st.brightness < 0) fail("its brightness is not finite");
    const uint32_t begin = st.round > 0 ? uint32_t(ends[size_t(st.round) - 1]) : 0;
    const uint32_t end = uint32_t(ends[size_t(st.round)]);
    for (size_t i = 0; i < n; ++i) {
        const PixelSums& p = st.sums[i];
        const std::array<float, kFloatsPerPixel> v = pixel_floats(p);
        for (float f : v)
            if (!std::isfinite(f)) fail("pixel " + std::to_string(i) + " has a non-finite sum");
        const float hits = p.features.alpha, even_hits = p.features_even.alpha;
        if (hits < 0 || hits > float(p.n) || even_hits < 0 || even_hits > hits || p.finger < -1 ||
            p.id < 0)
            fail("pixel " + std::to_string(i) + " has sums out of range");
        if (st.active[i] > 1) fail("pixel " + std::to_string(i) + " has a bad active flag");
        const bool ok = st.active[i]
                            ? p.n >= begin && p.n <= end && (p.n == end || (p.n - begin) % 16 == 0)
                            : p.n <= begin;
        if (!ok)
            fail("pixel " + std::to_string(i) + "'s sample count " + std::to_string(p.n) +
                 " does not fit round " + std::to_string(st.round));
    }
}

void check_checkpoint_path(const std::string& path) {
    namespace fs = std::filesystem;
    std::error_code ec;
    if (fs::is_directory(path, ec))
        throw InputError(path,
                         "is a folder; --checkpoint takes a file (e.g. " + path + "/render.ckpt)");
    fs::path dir = fs::path(path).parent_path();
    if (dir.empty()) dir = ".";
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir, ec))
        throw InputError(path, "cannot create the folder " + dir.string());
    if (::access(dir.c_str(), W_OK) != 0 ||
        (fs::exists(path, ec) && ::access(path.c_str(), W_OK) != 0))
        throw InputError(path, "cannot write the checkpoint here (not writable)");
}

double checkpoint_bytes(double pixels) {
    return double(kPreambleBytes + kSizesBytes + 8) + pixels * double(kPixelBytes + 1);
}

void write_checkpoint(const std::string& path, const CheckpointKey& key, const RenderState& st) {
    const std::string text = key_text(key);
    const size_t n = st.sums.size();
    std::string out;
    out.reserve(kPreambleBytes + text.size() + kSizesBytes + n * (kPixelBytes + 1) + 8);
    out.append(kMagic, 8);
    put<uint32_t>(out, kFormat);
    put<uint32_t>(out, uint32_t(text.size()));
    out += text;
    put<int32_t>(out, st.width);
    put<int32_t>(out, st.height);
    put<int32_t>(out, st.round);
    put<float>(out, st.brightness);
    put<uint64_t>(out, st.rays);
    put<uint64_t>(out, st.invalid_samples);
    for (const PixelSums& p : st.sums) {
        for (float f : pixel_floats(p)) put<float>(out, f);
        put<uint32_t>(out, p.n);
    }
    out.append(reinterpret_cast<const char*>(st.active.data()), st.active.size());
    put<uint64_t>(out, hash_bytes(out.data(), out.size()));
    write_atomically(path, [&](const std::string& tmp) {
        std::ofstream f(tmp, std::ios::binary);
        f.write(out.data(), std::streamsize(out.size()));
        f.close();
        if (!f) throw InputError(path, "cannot write the checkpoint");
    });
}

RenderState read_checkpoint(const std::string& path, const CheckpointKey& expected,
                            const RenderSettings& rs) {
    auto bad = [&](const std::string& what) -> InputError {
        return InputError(
            path, "not a valid checkpoint: " + what + " (delete it to start the render afresh)");
    };
    std::error_code ec;
    const uintmax_t file_size = std::filesystem::file_size(path, ec);
    if (ec) throw InputError(path, "cannot read the checkpoint: " + ec.message());
    std::ifstream f(path, std::ios::binary);
    if (!f) throw InputError(path, "cannot read the checkpoint");
    std::string head(kPreambleBytes, '\0');
    if (!f.read(head.data(), std::streamsize(head.size())))
        throw bad("truncated (" + std::to_string(file_size) + " bytes)");
    if (std::memcmp(head.data(), kMagic, 8) != 0) throw bad("it does not start with BLANCHCK");
    const char* p = head.data() + 8;
    const uint32_t format = get<uint32_t>(p), key_len = get<uint32_t>(p);
    if (format != kFormat)
        throw bad("format " + std::to_string(format) + ", this blanch reads format " +
                  std::to_string(kFormat));
    if (key_len > kMaxKeyBytes || kPreambleBytes + key_len + kSizesBytes > file_size)
        throw bad("truncated or corrupt header");
    std::string text(key_len, '\0');
    std::string sizes(kSizesBytes, '\0');
    if (!f.read(text.data(), key_len) || !f.read(sizes.data(), kSizesBytes))
        throw bad("truncated header");
    CheckpointKey stored;
    try {
        stored = parse_key(text);
    } catch (const std::invalid_argument& e) {
        throw bad(e.what());
    }
    const std::string diff = key_differences(stored, expected);
    if (!diff.empty())
        throw InputError(path, "checkpoint was written for a different job (" + diff +
                                   "); delete it or give another --checkpoint to start afresh");
    RenderState st;
    p = sizes.data();
    st.width = get<int32_t>(p);
    st.height = get<int32_t>(p);
    st.round = get<int32_t>(p);
    st.brightness = get<float>(p);
    st.rays = get<uint64_t>(p);
    st.invalid_samples = get<uint64_t>(p);
    if (st.width != rs.width || st.height != rs.height)
        throw bad("its film is " + std::to_string(st.width) + "x" + std::to_string(st.height) +
                  ", the render's " + std::to_string(rs.width) + "x" + std::to_string(rs.height));
    const size_t n = size_t(rs.width) * size_t(rs.height);
    const uintmax_t expected_size =
        kPreambleBytes + key_len + kSizesBytes + n * kPixelBytes + n + 8;
    if (file_size != expected_size)
        throw bad(std::string(file_size < expected_size ? "truncated" : "too long") + " (" +
                  std::to_string(file_size) + " bytes, expected " + std::to_string(expected_size) +
                  ")");
    // The checksum covers everything before it.
    std::string all(expected_size, '\0');
    f.seekg(0);
    if (!f.read(all.data(), std::streamsize(all.size()))) throw bad("truncated");
    p = all.data() + all.size() - 8;
    if (get<uint64_t>(p) != hash_bytes(all.data(), all.size() - 8))
        throw bad("its checksum does not match (the file is corrupt)");
    st.sums.resize(n);
    st.active.resize(n);
    p = all.data() + kPreambleBytes + key_len + kSizesBytes;
    for (PixelSums& s : st.sums) {
        float v[kFloatsPerPixel];
        for (float& x : v) x = get<float>(p);
        set_pixel_floats(s, v);
        s.n = get<uint32_t>(p);
    }
    std::memcpy(st.active.data(), p, n);
    try {
        check_render_state(st, rs);
    } catch (const std::invalid_argument& e) {
        throw bad(e.what());
    }
    return st;
}

}  // namespace blanch
