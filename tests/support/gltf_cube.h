// A cube as a user's own glTF file: 24 vertices (4 per face, so its edges are hard), 12
// counter-clockwise triangles, no skin; optionally the NORMAL attribute, either per face (what an
// exporter writes for a hard-edged cube) or "rounded" (each vertex's normal along its position,
// what no flat shading produces), and optionally a KHR_lights_punctual directional light.
#pragma once
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace blanch::testing {

enum class CubeNormals { None, PerFace, Rounded };

struct CubeGltf {
    float half_m = 0.05f;
    CubeNormals normals = CubeNormals::None;
    std::string node_scale;  // e.g. "[-1, 1, 1]": the cube node's scale, empty for none
    // A directional light shining along this direction (node rotated so its -Z points along
    // it), empty for none: three numbers, e.g. "-1, 0, -1".
    std::string light_direction;
    float light_lux = 683.0f;
};

/// A 10 cm cube with these normals.
inline CubeGltf cube_with(CubeNormals normals) {
    CubeGltf c;
    c.normals = normals;
    return c;
}

/// Writes `dir/stem.gltf` (with an embedded data: buffer) and returns its path. The mesh is
/// named "Cube", its node "cube-node".
inline std::string write_cube_gltf(const std::filesystem::path& dir, const std::string& stem,
                                   const CubeGltf& c = {}) {
    std::vector<float> pos, nrm;
    std::vector<uint16_t> idx;
    for (int axis = 0; axis < 3; ++axis)
        for (int sign : {1, -1}) {
            float n[3] = {0, 0, 0}, u[3] = {0, 0, 0}, v[3] = {0, 0, 0};
            n[axis] = float(sign);
            // u x v = n: (e_{a+1}, e_{a+2}) for +, swapped for -.
            u[(axis + (sign > 0 ? 1 : 2)) % 3] = 1;
            v[(axis + (sign > 0 ? 2 : 1)) % 3] = 1;
            const uint16_t base = uint16_t(pos.size() / 3);
            const float su[4] = {-1, 1, 1, -1}, sv[4] = {-1, -1, 1, 1};
            for (int k = 0; k < 4; ++k) {
                float p[3];
                for (int i = 0; i < 3; ++i) p[i] = c.half_m * (n[i] + su[k] * u[i] + sv[k] * v[i]);
                const float len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
                for (int i = 0; i < 3; ++i) {
                    pos.push_back(p[i]);
                    nrm.push_back(c.normals == CubeNormals::Rounded ? p[i] / len : n[i]);
                }
            }
            for (int k : {0, 1, 2, 0, 2, 3}) idx.push_back(uint16_t(base + k));
        }
    const bool with_normals = c.normals != CubeNormals::None;
    std::string bin(pos.size() * 4 + (with_normals ? nrm.size() * 4 : 0) + idx.size() * 2, '\0');
    size_t at = 0;
    std::memcpy(&bin[at], pos.data(), pos.size() * 4);
    at += pos.size() * 4;
    const size_t normal_offset = at;
    if (with_normals) {
        std::memcpy(&bin[at], nrm.data(), nrm.size() * 4);
        at += nrm.size() * 4;
    }
    const size_t index_offset = at;
    std::memcpy(&bin[at], idx.data(), idx.size() * 2);

    static const char* kBase64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string b64;
    for (size_t i = 0; i < bin.size(); i += 3) {
        uint32_t w = uint32_t(uint8_t(bin[i])) << 16;
        if (i + 1 < bin.size()) w |= uint32_t(uint8_t(bin[i + 1])) << 8;
        if (i + 2 < bin.size()) w |= uint32_t(uint8_t(bin[i + 2]));
        b64 += kBase64[(w >> 18) & 63];
        b64 += kBase64[(w >> 12) & 63];
        b64 += i + 1 < bin.size() ? kBase64[(w >> 6) & 63] : '=';
        b64 += i + 2 < bin.size() ? kBase64[w & 63] : '=';
    }
    const std::string h = std::to_string(c.half_m);
    const std::string n = std::to_string(pos.size() / 3);
    std::string attributes = R"("POSITION": 0)";
    std::string accessors = R"({"bufferView": 0, "componentType": 5126, "count": )" + n +
                            R"(, "type": "VEC3", "min": [-)" + h + ", -" + h + ", -" + h +
                            R"(], "max": [)" + h + ", " + h + ", " + h + "]}";
    std::string views =
        R"({"buffer": 0, "byteOffset": 0, "byteLength": )" + std::to_string(pos.size() * 4) + "}";
    int next = 1;
    if (with_normals) {
        attributes += R"(, "NORMAL": 1)";
        accessors +=
            R"(, {"bufferView": 1, "componentType": 5126, "count": )" + n + R"(, "type": "VEC3"})";
        views += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(normal_offset) +
                 R"(, "byteLength": )" + std::to_string(nrm.size() * 4) + "}";
        next = 2;
    }
    accessors += R"(, {"bufferView": )" + std::to_string(next) +
                 R"(, "componentType": 5123, "count": )" + std::to_string(idx.size()) +
                 R"(, "type": "SCALAR"})";
    views += R"(, {"buffer": 0, "byteOffset": )" + std::to_string(index_offset) +
             R"(, "byteLength": )" + std::to_string(idx.size() * 2) + "}";

    std::string nodes = R"({"name": "cube-node", "mesh": 0)" +
                        (c.node_scale.empty() ? std::string() : ", \"scale\": " + c.node_scale) +
                        "}";
    std::string scene_nodes = "[0]", lights;
    if (!c.light_direction.empty()) {
        // Rotate the node's -Z onto the direction: the shortest arc from (0, 0, -1).
        float d[3];
        std::sscanf(c.light_direction.c_str(), "%f , %f , %f", &d[0], &d[1], &d[2]);
        const float len = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
        for (float& x : d) x /= len;
        // q = (cross(a, b), 1 + dot(a, b)) normalised, a = (0, 0, -1).
        float q[4] = {d[1], -d[0], 0.0f, 1.0f - d[2]};
        const float ql = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
        for (float& x : q) x /= ql;
        nodes += R"(, {"name": "sun", "rotation": [)" + std::to_string(q[0]) + ", " +
                 std::to_string(q[1]) + ", " + std::to_string(q[2]) + ", " + std::to_string(q[3]) +
                 R"(], "extensions": {"KHR_lights_punctual": {"light": 0}}})";
        scene_nodes = "[0, 1]";
        lights = R"(, "extensionsUsed": ["KHR_lights_punctual"],
  "extensions": {"KHR_lights_punctual": {"lights": [{"type": "directional", "intensity": )" +
                 std::to_string(c.light_lux) + "}]}}";
    }
    std::string json = R"({"asset": {"version": "2.0"})" + lights + R"(,
  "scene": 0, "scenes": [{"nodes": )" +
                       scene_nodes + R"(}],
  "nodes": [)" + nodes +
                       R"(],
  "meshes": [{"name": "Cube", "primitives": [{"attributes": {)" +
                       attributes + R"(}, "indices": )" + std::to_string(next) + R"(}]}],
  "buffers": [{"byteLength": )" +
                       std::to_string(bin.size()) +
                       R"(, "uri": "data:application/octet-stream;base64,)" + b64 + R"("}],
  "bufferViews": [)" + views +
                       R"(],
  "accessors": [)" + accessors +
                       R"(]
})";
    const std::filesystem::path path = dir / (stem + ".gltf");
    std::ofstream(path, std::ios::binary) << json;
    return path.string();
}

}  // namespace blanch::testing
