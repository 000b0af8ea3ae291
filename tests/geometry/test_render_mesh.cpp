// Which meshes of a glTF file are subdivided, and how the others are drawn: a user's own
// hard-edged cube keeps its size, its vertices and its normals (the file's, else flat ones, as
// glTF asks), while the skinned hand is refined exactly as before.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "geometry/gltf.h"
#include "geometry/render_mesh.h"
#include "support/gltf_cube.h"
#include "support/scratch_dir.h"
#include "support/test_paths.h"

using namespace blanch;
using blanch::testing::cube_with;
using blanch::testing::CubeGltf;
using blanch::testing::CubeNormals;
using blanch::testing::write_cube_gltf;

namespace {

GltfAsset cube_asset(const std::string& stem, CubeGltf c = {}) {
    return load_gltf(write_cube_gltf(blanch::testing::scratch_dir("render_mesh"), stem, c));
}

Vec3 geometric_normal(const TriangleMesh& m, size_t t) {
    const Vec3 a = m.positions[m.indices[3 * t]], b = m.positions[m.indices[3 * t + 1]],
               c = m.positions[m.indices[3 * t + 2]];
    return normalize(cross(b - a, c - a));
}

// Every corner of every triangle carries the triangle's own geometric (outward) normal, so the
// interpolated shading normal is the face's everywhere on it: nothing is smoothed across an
// edge.
void expect_faceted(const TriangleMesh& m) {
    for (size_t t = 0; t < m.triangle_count(); ++t) {
        const Vec3 g = geometric_normal(m, t);
        EXPECT_GT(dot(g, m.positions[m.indices[3 * t]]), 0.0f) << "triangle " << t << " faces in";
        for (int k = 0; k < 3; ++k) {
            const Vec3 n = m.normals[m.indices[3 * t + k]];
            EXPECT_NEAR(dot(n, g), 1.0f, 1e-6f) << "triangle " << t << " corner " << k;
        }
    }
}

void expect_bounds(const TriangleMesh& m, float half) {
    Vec3 lo(1e30f), hi(-1e30f);
    for (const Vec3& p : m.positions) {
        lo = min(lo, p);
        hi = max(hi, p);
    }
    for (int i = 0; i < 3; ++i) {
        EXPECT_FLOAT_EQ(lo[i], -half);
        EXPECT_FLOAT_EQ(hi[i], half);
    }
}

}  // namespace

TEST(RenderMesh, UnskinnedCubeIsNotSubdividedAtTheDefaultLevel) {
    const GltfAsset cube = cube_asset("plain");
    const SubdivisionPlan plan;  // the default: the skinned meshes at level 2
    ASSERT_EQ(plan.skinned_level, 2);
    EXPECT_EQ(primitive_levels(cube, plan), std::vector<int>{0});
    TriangleMesh m = render_mesh(cube, {}, plan);
    EXPECT_EQ(m.triangle_count(), 12u);
    expect_bounds(m, 0.05f);
}

TEST(RenderMesh, CubeWithoutNormalsGetsFlatNormals) {
    TriangleMesh m = render_mesh(cube_asset("flat"), {}, {});
    EXPECT_EQ(m.positions.size(), 36u);  // three corners of its own per triangle
    expect_faceted(m);
}

TEST(RenderMesh, HardEdgedCubeWithPerFaceNormalsStaysFacetedUnwelded) {
    TriangleMesh m = render_mesh(cube_asset("faces", cube_with(CubeNormals::PerFace)), {}, {});
    EXPECT_EQ(m.positions.size(), 24u);  // the file's vertices, none welded across an edge
    expect_faceted(m);
}

TEST(RenderMesh, TheFilesNormalsAreUsedWhenGiven) {
    // Normals no flat or area-weighted shading would give: along each corner's position.
    TriangleMesh m = render_mesh(cube_asset("rounded", cube_with(CubeNormals::Rounded)), {}, {});
    ASSERT_EQ(m.positions.size(), 24u);
    for (size_t i = 0; i < m.positions.size(); ++i)
        EXPECT_NEAR(dot(m.normals[i], normalize(m.positions[i])), 1.0f, 1e-6f) << i;
}

TEST(RenderMesh, MirroringNodeKeepsTrianglesAndNormalsOutward) {
    CubeGltf c;
    c.node_scale = "[-1, 1, 1]";
    expect_faceted(render_mesh(cube_asset("mirrored", c), {}, {}));
    c.normals = CubeNormals::PerFace;
    expect_faceted(render_mesh(cube_asset("mirrored_normals", c), {}, {}));
}

TEST(RenderMesh, AMeshThatAsksForSubdivisionIsRefined) {
    const GltfAsset cube = cube_asset("asks", cube_with(CubeNormals::PerFace));
    SubdivisionPlan plan;
    plan.mesh_levels["Cube"] = 2;
    EXPECT_EQ(primitive_levels(cube, plan), std::vector<int>{2});
    TriangleMesh m = render_mesh(cube, {}, plan);
    EXPECT_EQ(m.triangle_count(), 12u * 16u);
    float extent = 0;
    for (const Vec3& p : m.positions)
        extent = std::max({extent, std::abs(p.x), std::abs(p.y), std::abs(p.z)});
    EXPECT_LT(extent, 0.049f);              // the limit surface rounds the corners in
    plan.mesh_levels = {{"cube-node", 1}};  // the node's name works too
    EXPECT_EQ(primitive_levels(cube, plan), std::vector<int>{1});
    EXPECT_EQ(mesh_names(cube), (std::vector<std::string>{"Cube", "cube-node"}));
}

TEST(RenderMesh, SkinnedHandIsRefinedExactlyAsTheWholeControlMesh) {
    const GltfAsset hand =
        load_gltf(blanch::testing::source_dir() + "/scenes/assets/hand/right.glb");
    SubdivisionPlan plan;
    plan.skinned_level = 1;
    TriangleMesh a = render_mesh(hand, {}, plan);
    TriangleMesh b = refine_mesh(skin_mesh(hand), std::nullopt, 1);
    ASSERT_EQ(a.positions.size(), b.positions.size());
    EXPECT_EQ(a.indices, b.indices);
    for (size_t i = 0; i < a.positions.size(); ++i) {
        ASSERT_EQ(a.positions[i], b.positions[i]) << i;
        ASSERT_EQ(a.normals[i], b.normals[i]) << i;
    }
}
