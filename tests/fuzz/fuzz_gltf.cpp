// Fuzz target: geometry/gltf, the glTF 2.0 loader (tinygltf's parse, then blanch's accessors,
// skins, nodes and cameras), and the skinning of what it loaded at the rest pose (what a
// render does next with it). The input is the file: a .glb when it starts with the GLB magic,
// else a .gltf, written to a scratch folder (load_gltf reads a path, and buffers by URI
// relative to it).
#include <cstring>

#include "geometry/gltf.h"
#include "geometry/skinning.h"
#include "tests/fuzz/fuzz_target.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
    const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
    const std::string path =
        blanch::fuzz::scratch().write(glb ? "fuzz.glb" : "fuzz.gltf", data, size);
    return blanch::fuzz::run([&] { blanch::skin_mesh(blanch::load_gltf(path), blanch::Pose{}); });
}
