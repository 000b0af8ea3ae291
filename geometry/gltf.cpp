// glTF 2.0 loading through Debian's compiled tinygltf (which carries the implementation and
// stb_image: no TINYGLTF_IMPLEMENTATION here). Every index the file gives is checked before it
// is followed, so a corrupt file is an InputError, never a crash. Accessor rules follow the
// glTF 2.0 specification, section 3.6 ("Binary data storage") and 3.7 ("Geometry").
#include "geometry/gltf.h"

#include <tiny_gltf.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>

#include "core/color.h"
#include "core/error.h"
#include "core/input_guard.h"

namespace blanch {

namespace {

namespace fs = std::filesystem;

struct Loader {
    const std::string& path;
    const tinygltf::Model& model;

    [[noreturn]] void fail(const std::string& what) const { throw InputError(path, what); }

    // An accessor without a bufferView reads as zeros. Its count is bounded by the bytes the
    // file carries (at least 64 Ki), so a lying count cannot make us allocate without limit.
    size_t max_implicit_count() const {
        size_t bytes = 0;
        for (const auto& b : model.buffers) bytes += b.data.size();
        return std::max<size_t>(bytes, 65536);
    }

    // A node's numbers: all finite (the matrix, or TRS with a unit quaternion and no zero
    // scale), so no transform built from them is singular or NaN.
    static std::string node_label(const tinygltf::Node& n, size_t i) {
        return "node " + std::to_string(i) + (n.name.empty() ? std::string() : " '" + n.name + "'");
    }

    void check_node_numbers(const tinygltf::Node& n, size_t i) const {
        const std::string what = node_label(n, i);
        auto all_finite = [](const std::vector<double>& xs) {
            for (double x : xs)
                if (!std::isfinite(x) || std::abs(x) > 3.0e38) return false;
            return true;
        };
        if (!n.matrix.empty() && n.matrix.size() != 16)
            fail(what + ": matrix has " + std::to_string(n.matrix.size()) + " numbers, not 16");
        if (!all_finite(n.matrix)) fail(what + ": matrix has a number that is not finite");
        if (!all_finite(n.translation) || !all_finite(n.rotation) || !all_finite(n.scale))
            fail(what + ": translation, rotation or scale has a number that is not finite");
        if (!n.translation.empty() && n.translation.size() != 3)
            fail(what + ": translation needs 3 numbers");
        if (!n.rotation.empty()) {
            if (n.rotation.size() != 4) fail(what + ": rotation needs 4 numbers (a quaternion)");
            double len = std::sqrt(n.rotation[0] * n.rotation[0] + n.rotation[1] * n.rotation[1] +
                                   n.rotation[2] * n.rotation[2] + n.rotation[3] * n.rotation[3]);
            // glTF requires unit quaternions; tolerate exporters' rounding, refuse the rest.
            if (std::abs(len - 1.0) > 1e-2)
                fail(what + ": rotation quaternion has length " + std::to_string(len) + ", not 1");
        }
        if (!n.scale.empty()) {
            if (n.scale.size() != 3) fail(what + ": scale needs 3 numbers");
            for (double x : n.scale)
                if (std::abs(x) < 1e-12) fail(what + ": scale has a zero component");
        }
    }

    static bool finite_matrix(const Mat4& m) {
        for (float x : m.m)
            if (!std::isfinite(x)) return false;
        return true;
    }

    // A view of an accessor's elements after every bound is checked.
    struct View {
        const unsigned char* data = nullptr;  // null: the accessor has no bufferView (all zeros)
        size_t stride = 0, count = 0;
        int components = 0, component_type = 0;
        bool normalized = false;
    };

    View view(int accessor_index, const std::string& what, std::initializer_list<int> types) const {
        if (accessor_index < 0 || size_t(accessor_index) >= model.accessors.size())
            fail(what + ": accessor " + std::to_string(accessor_index) + " does not exist");
        const tinygltf::Accessor& a = model.accessors[accessor_index];
        const std::string name = what + " (accessor " + std::to_string(accessor_index) + ")";
        bool type_ok = false;
        for (int t : types) type_ok |= a.type == t;
        if (!type_ok) fail(name + ": unexpected element type");
        if (a.sparse.isSparse) fail(name + ": sparse accessors are not supported");
        View v;
        v.count = a.count;
        v.components = tinygltf::GetNumComponentsInType(a.type);
        v.component_type = a.componentType;
        v.normalized = a.normalized;
        int component_bytes = tinygltf::GetComponentSizeInBytes(a.componentType);
        if (v.components <= 0 || component_bytes <= 0) fail(name + ": bad component type");
        size_t element_bytes = size_t(v.components) * component_bytes;
        if (a.bufferView < 0) {  // spec: zeros; the count still has to fit the file
            if (v.count > max_implicit_count())
                fail(name + ": " + std::to_string(v.count) +
                     " elements without a bufferView (more than the file's " +
                     std::to_string(max_implicit_count()) + " bytes of buffers could index)");
            return v;
        }
        if (size_t(a.bufferView) >= model.bufferViews.size())
            fail(name + ": bufferView " + std::to_string(a.bufferView) + " does not exist");
        const tinygltf::BufferView& bv = model.bufferViews[a.bufferView];
        if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size())
            fail(name + ": buffer " + std::to_string(bv.buffer) + " does not exist");
        const std::vector<unsigned char>& buf = model.buffers[bv.buffer].data;
        // Every sum and product below is checked before it is formed: offsets and counts come
        // from the file and may be anything up to 2^64 - 1.
        if (bv.byteOffset > buf.size() || bv.byteLength > buf.size() - bv.byteOffset)
            fail(name + ": bufferView " + std::to_string(a.bufferView) +
                 " runs past the end of its buffer (offset " + std::to_string(bv.byteOffset) +
                 " + length " + std::to_string(bv.byteLength) + " > " + std::to_string(buf.size()) +
                 " bytes)");
        if (bv.byteStride != 0 && (bv.byteStride < 4 || bv.byteStride > 252))
            fail(name + ": bufferView " + std::to_string(a.bufferView) + " byteStride " +
                 std::to_string(bv.byteStride) + " outside glTF's 4..252");
        v.stride = bv.byteStride ? bv.byteStride : element_bytes;
        if (v.stride < element_bytes) fail(name + ": byteStride smaller than an element");
        if (v.count > 0) {
            // The last element must end inside the view: offset + stride (count - 1) + element.
            const size_t room = bv.byteLength;
            bool fits = a.byteOffset <= room && element_bytes <= room - a.byteOffset &&
                        v.count - 1 <= (room - a.byteOffset - element_bytes) / v.stride;
            if (!fits)
                fail(name + ": accessor out of range (offset " + std::to_string(a.byteOffset) +
                     ", " + std::to_string(v.count) + " elements of stride " +
                     std::to_string(v.stride) + "; bufferView " + std::to_string(a.bufferView) +
                     " has " + std::to_string(bv.byteLength) + " bytes)");
        }
        v.data = buf.data() + bv.byteOffset + a.byteOffset;
        return v;
    }

    // One component as a float, applying glTF's normalisation rules for integer types.
    static float component(const View& v, size_t element, int c) {
        if (!v.data) return 0.0f;
        const unsigned char* p =
            v.data + element * v.stride + c * tinygltf::GetComponentSizeInBytes(v.component_type);
        auto load = [p](auto sample) {
            std::memcpy(&sample, p, sizeof sample);
            return sample;
        };
        switch (v.component_type) {
            case TINYGLTF_COMPONENT_TYPE_FLOAT:
                return load(float());
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
                float x = load(uint8_t());
                return v.normalized ? x / 255.0f : x;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                float x = load(uint16_t());
                return v.normalized ? x / 65535.0f : x;
            }
            case TINYGLTF_COMPONENT_TYPE_BYTE: {
                float x = load(int8_t());
                return v.normalized ? std::max(x / 127.0f, -1.0f) : x;
            }
            case TINYGLTF_COMPONENT_TYPE_SHORT: {
                float x = load(int16_t());
                return v.normalized ? std::max(x / 32767.0f, -1.0f) : x;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
                return float(load(uint32_t()));
            default:
                return 0.0f;
        }
    }

    static uint32_t integer(const View& v, size_t element, int c) {
        if (!v.data) return 0;
        const unsigned char* p =
            v.data + element * v.stride + c * tinygltf::GetComponentSizeInBytes(v.component_type);
        switch (v.component_type) {
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
                return *p;
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
                uint16_t x;
                std::memcpy(&x, p, 2);
                return x;
            }
            case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: {
                uint32_t x;
                std::memcpy(&x, p, 4);
                return x;
            }
            default:
                return 0;
        }
    }

    void require_integer(const View& v, const std::string& what) const {
        if (v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE &&
            v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT &&
            v.component_type != TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT)
            fail(what + ": must be unsigned integers");
    }

    static std::string name_of(int accessor, const std::string& what) {
        return what + " (accessor " + std::to_string(accessor) + ")";
    }

    std::vector<Vec3> vec3s(int accessor, const std::string& what) const {
        View v = view(accessor, what, {TINYGLTF_TYPE_VEC3});
        std::vector<Vec3> out(v.count);
        for (size_t i = 0; i < v.count; ++i) {
            out[i] = {component(v, i, 0), component(v, i, 1), component(v, i, 2)};
            if (!is_finite(out[i]))
                fail(name_of(accessor, what) + ": element " + std::to_string(i) + " is not finite");
        }
        return out;
    }

    std::vector<Vec2> vec2s(int accessor, const std::string& what) const {
        View v = view(accessor, what, {TINYGLTF_TYPE_VEC2});
        std::vector<Vec2> out(v.count);
        for (size_t i = 0; i < v.count; ++i) {
            out[i] = {component(v, i, 0), component(v, i, 1)};
            if (!std::isfinite(out[i].x) || !std::isfinite(out[i].y))
                fail(name_of(accessor, what) + ": element " + std::to_string(i) + " is not finite");
        }
        return out;
    }

    Rgb color(const std::vector<double>& c, Rgb fallback) const {
        return c.size() >= 3 ? Rgb(float(c[0]), float(c[1]), float(c[2])) : fallback;
    }

    // Unrolls strips and fans into a triangle list (glTF 2.0, section 3.7.2.1).
    std::vector<uint32_t> triangles(const tinygltf::Primitive& prim, size_t vertex_count,
                                    const std::string& what) const {
        std::vector<uint32_t> idx;
        if (prim.indices >= 0) {
            View v = view(prim.indices, what + " indices", {TINYGLTF_TYPE_SCALAR});
            require_integer(v, what + " indices");
            idx.resize(v.count);
            for (size_t i = 0; i < v.count; ++i) {
                idx[i] = integer(v, i, 0);
                if (idx[i] >= vertex_count)
                    fail(what + ": index " + std::to_string(idx[i]) + " out of range (" +
                         std::to_string(vertex_count) + " vertices)");
            }
        } else {
            idx.resize(vertex_count);
            for (size_t i = 0; i < vertex_count; ++i) idx[i] = uint32_t(i);
        }
        std::vector<uint32_t> tris;
        if (prim.mode == TINYGLTF_MODE_TRIANGLES) {
            if (idx.size() % 3) fail(what + ": index count is not a multiple of 3");
            return idx;
        }
        for (size_t i = 0; i + 2 < idx.size(); ++i) {
            if (prim.mode == TINYGLTF_MODE_TRIANGLE_STRIP) {
                // Every other triangle of a strip is flipped to keep a consistent winding.
                bool odd = i % 2;
                tris.insert(tris.end(),
                            {idx[i + (odd ? 1 : 0)], idx[i + (odd ? 0 : 1)], idx[i + 2]});
            } else {  // fan
                tris.insert(tris.end(), {idx[0], idx[i + 1], idx[i + 2]});
            }
        }
        return tris;
    }

    GltfPrimitive primitive(const tinygltf::Primitive& prim, int node, int mesh, int index) const {
        const std::string what =
            "mesh " + std::to_string(mesh) + " primitive " + std::to_string(index);
        GltfPrimitive out;
        out.node = node;
        out.mesh = mesh;
        out.mesh_name = model.meshes[size_t(mesh)].name;
        if (prim.material >= 0 && size_t(prim.material) >= model.materials.size())
            fail(what + ": material " + std::to_string(prim.material) + " does not exist");
        out.material = prim.material;
        auto attribute = [&](const char* name) {
            auto it = prim.attributes.find(name);
            return it == prim.attributes.end() ? -1 : it->second;
        };
        int pos = attribute("POSITION");
        if (pos < 0) fail(what + ": no POSITION attribute");
        out.positions = vec3s(pos, what + " POSITION");
        size_t n = out.positions.size();
        auto check_count = [&](size_t count, const char* name) {
            if (count != n)
                fail(what + ": " + name + " has " + std::to_string(count) +
                     " elements, POSITION has " + std::to_string(n));
        };
        if (int a = attribute("NORMAL"); a >= 0) {
            out.normals = vec3s(a, what + " NORMAL");
            check_count(out.normals.size(), "NORMAL");
        }
        if (int a = attribute("TEXCOORD_0"); a >= 0) {
            out.uvs = vec2s(a, what + " TEXCOORD_0");
            check_count(out.uvs.size(), "TEXCOORD_0");
        }
        int ja = attribute("JOINTS_0"), wa = attribute("WEIGHTS_0");
        if ((ja >= 0) != (wa >= 0)) fail(what + ": JOINTS_0 and WEIGHTS_0 must come together");
        if (ja >= 0) {
            View j = view(ja, what + " JOINTS_0", {TINYGLTF_TYPE_VEC4});
            require_integer(j, what + " JOINTS_0");
            View w = view(wa, what + " WEIGHTS_0", {TINYGLTF_TYPE_VEC4});
            check_count(j.count, "JOINTS_0");
            check_count(w.count, "WEIGHTS_0");
            out.joints.resize(n);
            out.weights.resize(n);
            for (size_t i = 0; i < n; ++i)
                for (int c = 0; c < 4; ++c) {
                    uint32_t joint = integer(j, i, c);
                    if (joint > 0xFFFF) fail(what + ": JOINTS_0 value out of range");
                    out.joints[i][c] = uint16_t(joint);
                    float weight = component(w, i, c);
                    if (!std::isfinite(weight) || weight < 0)
                        fail(name_of(wa, what + " WEIGHTS_0") + ": element " + std::to_string(i) +
                             " has a weight that is negative or not finite");
                    out.weights[i][c] = weight;
                }
        }
        // Degenerate triangles: ones that repeat a vertex have no surface and would confuse
        // subdivision's topology, so they are dropped; zero-area ones between distinct vertices
        // are kept (rays never hit them). Both are counted for `blanch info`.
        std::vector<uint32_t> tris = triangles(prim, n, what);
        out.indices.reserve(tris.size());
        for (size_t t = 0; t + 2 < tris.size(); t += 3) {
            uint32_t a = tris[t], b = tris[t + 1], c = tris[t + 2];
            if (a == b || b == c || a == c) {
                ++out.dropped_triangles;
                continue;
            }
            Vec3 pa = out.positions[a];
            if (length(cross(out.positions[b] - pa, out.positions[c] - pa)) == 0.0f)
                ++out.zero_area_triangles;
            out.indices.insert(out.indices.end(), {a, b, c});
        }
        return out;
    }

    // Decodes an 8- or 16-bit sRGB image (as stb_image left it) to linear RGB(A).
    std::shared_ptr<const Image> texture(int texture_index, const std::string& material) const {
        const std::string what = "material '" + material + "' base colour texture";
        if (texture_index < 0 || size_t(texture_index) >= model.textures.size())
            fail(what + ": texture " + std::to_string(texture_index) + " does not exist");
        int source = model.textures[texture_index].source;
        if (source < 0 || size_t(source) >= model.images.size())
            fail(what + ": image " + std::to_string(source) + " does not exist");
        const tinygltf::Image& im = model.images[source];
        std::string label = im.uri.empty() ? "image " + std::to_string(source) : "'" + im.uri + "'";
        if (im.image.empty() || im.width <= 0 || im.height <= 0)
            fail("missing texture " + label + " (" + what + ")");
        int c = im.component;
        int bytes = im.bits == 16 ? 2 : 1;
        if (c < 1 || c > 4 || (im.bits != 8 && im.bits != 16) ||
            im.image.size() < size_t(im.width) * im.height * c * bytes)
            fail("texture " + label + ": unsupported or inconsistent pixel data");
        bool alpha = c == 2 || c == 4;
        auto img = std::make_shared<Image>(im.width, im.height, alpha ? 4 : 3);
        const float scale = bytes == 2 ? 1.0f / 65535.0f : 1.0f / 255.0f;
        for (int y = 0; y < im.height; ++y)
            for (int x = 0; x < im.width; ++x) {
                size_t base = (size_t(y) * im.width + x) * c;
                auto sample = [&](int k) {
                    size_t i = (base + k) * bytes;
                    float v = bytes == 2 ? float(im.image[i] | (im.image[i + 1] << 8))
                                         : float(im.image[i]);
                    return v * scale;
                };
                Rgb rgb = c >= 3 ? Rgb(sample(0), sample(1), sample(2)) : Rgb(sample(0));
                img->set_rgb(x, y, srgb_to_linear(rgb));
                if (alpha) img->at(x, y, 3) = sample(c - 1);  // alpha is linear already
            }
        return img;
    }
};

std::string one_line(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    for (char& ch : s) {
        if (ch == '\n')
            ch = ';';
        else if (static_cast<unsigned char>(ch) < 0x20 || static_cast<unsigned char>(ch) >= 0x7F)
            ch = '?';  // parsers quote the offending bytes: keep the message printable
    }
    return s;
}

tinygltf::Model parse(const std::string& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) throw InputError(path, "file not found");
    if (fs::is_directory(path, ec)) throw InputError(path, "is a directory, not a glTF file");
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "cannot open file");
    std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)),
                                     std::istreambuf_iterator<char>());
    if (bytes.empty()) throw InputError(path, "empty file");

    tinygltf::TinyGLTF gltf;
    gltf.SetPreserveImageChannels(true);  // keep the file's channel count (grey, alpha)
    tinygltf::Model model;
    std::string err, warn;
    std::string base_dir = fs::path(path).parent_path().string();
    bool ok;
    if (bytes.size() >= 4 && std::memcmp(bytes.data(), "glTF", 4) == 0) {
        // Check the GLB header ourselves to say "truncated" rather than a parser's guess.
        if (bytes.size() < 20) throw InputError(path, "truncated .glb: no complete header");
        uint32_t declared;
        std::memcpy(&declared, bytes.data() + 8, 4);
        if (declared > bytes.size())
            throw InputError(path, "truncated .glb: header says " + std::to_string(declared) +
                                       " bytes, file has " + std::to_string(bytes.size()));
        ok = gltf.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), unsigned(bytes.size()),
                                       base_dir);
    } else {
        if (bytes[0] != '{' && bytes[0] != ' ' && bytes[0] != '\n' && bytes[0] != '\t' &&
            bytes[0] != '\r' && bytes[0] != 0xEF /* UTF-8 BOM */)
            throw InputError(path, "not a glTF file (neither GLB magic nor JSON)");
        ok = gltf.LoadASCIIFromString(&model, &err, &warn,
                                      reinterpret_cast<const char*>(bytes.data()),
                                      unsigned(bytes.size()), base_dir);
    }
    if (!ok) throw InputError(path, "invalid glTF: " + one_line(err.empty() ? warn : err));
    return model;
}

// Nodes: local transforms (checked), then parents from the children lists.
void read_nodes(const Loader& L, GltfAsset& asset) {
    const tinygltf::Model& model = L.model;
    const size_t node_count = model.nodes.size();
    asset.nodes.resize(node_count);
    for (size_t i = 0; i < node_count; ++i) {
        const tinygltf::Node& n = model.nodes[i];
        GltfNode& g = asset.nodes[i];
        g.name = n.name;
        g.mesh = n.mesh;
        g.skin = n.skin;
        g.camera = n.camera;
        if (n.mesh >= 0 && size_t(n.mesh) >= model.meshes.size())
            L.fail("node " + std::to_string(i) + ": mesh " + std::to_string(n.mesh) +
                   " does not exist");
        if (n.skin >= 0 && size_t(n.skin) >= model.skins.size())
            L.fail("node " + std::to_string(i) + ": skin " + std::to_string(n.skin) +
                   " does not exist");
        if (n.camera >= 0 && size_t(n.camera) >= model.cameras.size())
            L.fail("node " + std::to_string(i) + ": camera does not exist");
        L.check_node_numbers(n, i);
        if (n.matrix.size() == 16) {
            g.local = Mat4::from_column_major(n.matrix.data());
            Trs trs = decompose_trs(g.local);
            if (!is_finite(trs.scale) || !is_finite(trs.translation) ||
                std::min({trs.scale.x, trs.scale.y, trs.scale.z}) < 1e-12f)
                L.fail(Loader::node_label(n, i) + ": matrix is singular (a zero scale)");
            g.translation = trs.translation;
            g.rotation = trs.rotation;
            g.scale = trs.scale;
        } else {
            if (n.translation.size() == 3)
                g.translation = {float(n.translation[0]), float(n.translation[1]),
                                 float(n.translation[2])};
            if (n.rotation.size() == 4)
                g.rotation = Quat(float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2]),
                                  float(n.rotation[3]))
                                 .normalized();
            if (n.scale.size() == 3)
                g.scale = {float(n.scale[0]), float(n.scale[1]), float(n.scale[2])};
            g.local = Mat4::from_trs(g.translation, g.rotation, g.scale);
        }
        if (auto it = n.extensions.find("KHR_lights_punctual"); it != n.extensions.end()) {
            const tinygltf::Value& light = it->second.Get("light");
            if (light.IsNumber()) g.light = light.GetNumberAsInt();
            if (g.light >= int(model.lights.size()) || g.light < -1)
                L.fail("node " + std::to_string(i) + ": light does not exist");
        }
        for (int c : n.children) {
            if (c < 0 || size_t(c) >= node_count)
                L.fail("node " + std::to_string(i) + ": child " + std::to_string(c) +
                       " does not exist");
            if (asset.nodes[c].parent >= 0 || size_t(c) == i)
                L.fail("node " + std::to_string(c) + " has more than one parent");
            asset.nodes[c].parent = int(i);
            g.children.push_back(c);
        }
    }
}

// World transforms, parents first; a cycle is found as a chain longer than the node count.
void compute_world_transforms(const Loader& L, GltfAsset& asset) {
    const size_t node_count = asset.nodes.size();
    asset.node_world.assign(node_count, Mat4());
    std::vector<char> done(node_count, 0);
    for (size_t i = 0; i < node_count; ++i) {
        std::vector<int> chain;
        for (int n = int(i); n >= 0 && !done[n]; n = asset.nodes[n].parent) {
            chain.push_back(n);
            if (chain.size() > node_count) L.fail("node hierarchy has a cycle");
        }
        for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
            int p = asset.nodes[*it].parent;
            asset.node_world[*it] =
                p >= 0 ? asset.node_world[p] * asset.nodes[*it].local : asset.nodes[*it].local;
            done[*it] = 1;
            if (!Loader::finite_matrix(asset.node_world[*it]))
                L.fail("node " + std::to_string(*it) +
                       ": world transform overflows (scales or translations too large)");
        }
    }
}

// The nodes of the displayed scene (all nodes when the file has no scenes).
std::vector<char> displayed_nodes(const Loader& L, const GltfAsset& asset) {
    const tinygltf::Model& model = L.model;
    const size_t node_count = asset.nodes.size();
    std::vector<char> in_scene(node_count, model.scenes.empty() ? 1 : 0);
    if (!model.scenes.empty()) {
        int s = model.defaultScene >= 0 ? model.defaultScene : 0;
        if (size_t(s) >= model.scenes.size()) L.fail("default scene does not exist");
        std::vector<int> stack;
        for (int r : model.scenes[s].nodes) {
            if (r < 0 || size_t(r) >= node_count) L.fail("scene names a node that does not exist");
            stack.push_back(r);
        }
        while (!stack.empty()) {
            int n = stack.back();
            stack.pop_back();
            in_scene[n] = 1;
            for (int c : asset.nodes[n].children) stack.push_back(c);
        }
    }
    return in_scene;
}

// Materials, sharing decoded images between materials.
void read_materials(const Loader& L, GltfAsset& asset) {
    std::map<int, std::shared_ptr<const Image>> textures;
    for (const tinygltf::Material& m : L.model.materials) {
        GltfMaterial g;
        g.name = m.name;
        const auto& pbr = m.pbrMetallicRoughness;
        g.base_color_factor = L.color(pbr.baseColorFactor, Rgb(1.0f));
        if (pbr.baseColorFactor.size() == 4) g.base_alpha_factor = float(pbr.baseColorFactor[3]);
        g.roughness_factor = float(pbr.roughnessFactor);
        g.metallic_factor = float(pbr.metallicFactor);
        if (!is_finite(g.base_color_factor) || !std::isfinite(g.base_alpha_factor) ||
            !std::isfinite(g.roughness_factor) || !std::isfinite(g.metallic_factor))
            L.fail("material " + std::to_string(asset.materials.size()) + " '" + m.name +
                   "': a factor is not finite");
        if (int t = pbr.baseColorTexture.index; t >= 0) {
            auto it = textures.find(t);
            if (it == textures.end()) it = textures.emplace(t, L.texture(t, m.name)).first;
            g.base_color_texture = it->second;
        }
        asset.materials.push_back(std::move(g));
    }
}

// Skins: joints and inverse bind matrices.
void read_skins(const Loader& L, GltfAsset& asset) {
    const tinygltf::Model& model = L.model;
    const size_t node_count = asset.nodes.size();
    for (size_t si = 0; si < model.skins.size(); ++si) {
        const tinygltf::Skin& s = model.skins[si];
        GltfSkin g;
        g.name = s.name;
        for (int j : s.joints) {
            if (j < 0 || size_t(j) >= node_count)
                L.fail("skin " + std::to_string(si) + ": joint node " + std::to_string(j) +
                       " does not exist");
            g.joints.push_back(j);
        }
        g.inverse_bind_matrices.assign(g.joints.size(), Mat4());
        if (s.inverseBindMatrices >= 0) {
            auto v =
                L.view(s.inverseBindMatrices, "skin " + std::to_string(si) + " inverseBindMatrices",
                       {TINYGLTF_TYPE_MAT4});
            if (v.count < g.joints.size())
                L.fail("skin " + std::to_string(si) + ": fewer inverse bind matrices than joints");
            for (size_t j = 0; j < g.joints.size(); ++j) {
                float e[16];
                for (int c = 0; c < 16; ++c) {
                    e[c] = Loader::component(v, j, c);
                    if (!std::isfinite(e[c]))
                        L.fail("skin " + std::to_string(si) + " inverseBindMatrices (accessor " +
                               std::to_string(s.inverseBindMatrices) + "): matrix " +
                               std::to_string(j) + " is not finite");
                }
                g.inverse_bind_matrices[j] = Mat4::from_column_major(e);
            }
        }
        asset.skins.push_back(std::move(g));
    }
}

// Node i's triangle primitives (points and lines have no surface to render), with its skin's
// joint indices checked.
void read_primitives(const Loader& L, size_t i, GltfAsset& asset) {
    const GltfNode& n = asset.nodes[i];
    if (n.mesh >= 0) {
        const tinygltf::Mesh& mesh = L.model.meshes[n.mesh];
        for (size_t p = 0; p < mesh.primitives.size(); ++p) {
            const tinygltf::Primitive& prim = mesh.primitives[p];
            if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != TINYGLTF_MODE_TRIANGLE_STRIP &&
                prim.mode != TINYGLTF_MODE_TRIANGLE_FAN)
                continue;  // points and lines have no surface to render
            GltfPrimitive g = L.primitive(prim, int(i), n.mesh, int(p));
            if (!g.joints.empty() && n.skin >= 0) {
                size_t joint_count = asset.skins[n.skin].joints.size();
                for (const auto& j : g.joints)
                    for (uint16_t k : j)
                        if (k >= joint_count)
                            L.fail("mesh " + std::to_string(n.mesh) + ": JOINTS_0 value " +
                                   std::to_string(k) + " out of range (skin has " +
                                   std::to_string(joint_count) + " joints)");
            }
            if (!g.indices.empty()) asset.primitives.push_back(std::move(g));
        }
    }
}

// Node i's camera, if it is the first perspective one.
void read_camera(const Loader& L, size_t i, GltfAsset& asset) {
    const GltfNode& n = asset.nodes[i];
    const Mat4& world = asset.node_world[i];
    if (n.camera >= 0 && !asset.camera && L.model.cameras[n.camera].type == "perspective") {
        const tinygltf::Camera& c = L.model.cameras[n.camera];
        GltfCamera cam;
        cam.name = c.name.empty() ? n.name : c.name;
        cam.from = world.transform_point(Vec3(0));
        Vec3 forward =
            normalize(world.transform_vector(Vec3(0, 0, -1)));  // glTF cameras look down -Z
        Vec3 up = world.transform_vector(Vec3(0, 1, 0));
        cam.at = cam.from + forward;
        cam.up = normalize(up - forward * dot(up, forward));
        cam.yfov_rad = float(c.perspective.yfov);
        cam.aspect_ratio = float(c.perspective.aspectRatio);
        cam.znear_m = float(c.perspective.znear);
        const std::string label =
            "camera " + std::to_string(n.camera) + " (node " + std::to_string(i) + ")";
        if (!is_finite(cam.from) || !is_finite(cam.at) || !is_finite(cam.up) ||
            length(cam.at - cam.from) < 0.5f)
            L.fail(label + ": its node's transform gives no usable view direction");
        if (!(cam.yfov_rad > 0 && cam.yfov_rad < 3.14159f))
            L.fail(label + ": yfov " + std::to_string(c.perspective.yfov) +
                   " rad is outside (0, pi)");
        if (!(cam.aspect_ratio >= 0 && std::isfinite(cam.aspect_ratio)) ||
            !(cam.znear_m >= 0 && std::isfinite(cam.znear_m)))
            L.fail(label + ": aspectRatio and znear must be finite and not negative");
        asset.camera = cam;
    }
}

// Node i's KHR_lights_punctual light, if any.
void read_light(const Loader& L, size_t i, GltfAsset& asset) {
    const GltfNode& n = asset.nodes[i];
    const Mat4& world = asset.node_world[i];
    if (n.light >= 0) {
        const tinygltf::Light& l = L.model.lights[n.light];
        GltfLight g;
        g.name = l.name.empty() ? n.name : l.name;
        if (l.type == "directional")
            g.type = GltfLight::Type::Directional;
        else if (l.type == "spot")
            g.type = GltfLight::Type::Spot;
        else if (l.type == "point")
            g.type = GltfLight::Type::Point;
        else
            L.fail("light '" + g.name + "': unknown type '" + l.type + "'");
        g.color = L.color(l.color, Rgb(1.0f));
        g.intensity = float(l.intensity);
        g.range_m = float(l.range);
        g.position = world.transform_point(Vec3(0));
        g.direction = normalize(world.transform_vector(Vec3(0, 0, -1)));
        g.inner_cone_rad = float(l.spot.innerConeAngle);
        g.outer_cone_rad = float(l.spot.outerConeAngle);
        const std::string label =
            "light " + std::to_string(n.light) + " (node " + std::to_string(i) + ")";
        if (!std::isfinite(g.intensity) || g.intensity < 0 || !is_finite(g.color) ||
            std::min({g.color.x, g.color.y, g.color.z}) < 0)
            L.fail(label + ": intensity and colour must be finite and not negative");
        if (!std::isfinite(g.range_m) || g.range_m < 0 || !std::isfinite(g.inner_cone_rad) ||
            !std::isfinite(g.outer_cone_rad))
            L.fail(label + ": range and cone angles must be finite");
        if (!is_finite(g.direction)) L.fail(label + ": its node gives no direction");
        asset.lights.push_back(g);
    }
}

}  // namespace

int GltfAsset::find_node(const std::string& name) const {
    for (size_t i = 0; i < nodes.size(); ++i)
        if (nodes[i].name == name) return int(i);
    return -1;
}

static GltfAsset load_gltf_file(const std::string& path) {
    tinygltf::Model model = parse(path);
    Loader L{path, model};
    GltfAsset asset;
    asset.path = path;
    read_nodes(L, asset);
    compute_world_transforms(L, asset);
    const std::vector<char> in_scene = displayed_nodes(L, asset);
    read_materials(L, asset);
    read_skins(L, asset);
    for (size_t i = 0; i < asset.nodes.size(); ++i) {
        if (!in_scene[i]) continue;
        read_primitives(L, i, asset);
        read_camera(L, i, asset);
        read_light(L, i, asset);
    }
    if (asset.primitives.empty()) L.fail("no mesh: the scene has no triangle primitives");
    return asset;
}

GltfAsset load_gltf(const std::string& path) {
    return reading_input(path, [&] { return load_gltf_file(path); });
}

}  // namespace blanch
