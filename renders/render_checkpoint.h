// The resumable state of a render (its film accumulators between two passes of the render
// loop) and its checkpoint file. A render stopped anywhere (a cancel, a time limit, a
// checkpoint) leaves every pixel with the samples of whole 16-sample packets it took, in
// sample-index order, in its sums; the loop resumes each pixel at its own sample count, so a
// render resumed from a checkpoint takes the same samples in the same packets and adds them
// in the same order as one that never stopped: the image is bit-identical.
//
// The file (little-endian, this machine's float format): "BLANCHCK", format version, the key
// (text lines "name=value": everything that determines the image, written by the caller),
// the sizes, the round in progress, the adaptive brightness floor, the counters, each
// pixel's sums and active flag, and a 64-bit checksum of all that. Reading validates the
// header, the sizes against the file's length before allocating, the checksum, and every
// value (finite, in range, consistent with the round) before the render sees it.
#pragma once
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/vec.h"
#include "renders/path_integrator.h"
#include "scenes/job.h"

namespace blanch {

/// The sums of a pixel's AOVs over the samples whose path hit something; `alpha` counts them.
struct FeatureSums {
    Rgb albedo{0, 0, 0}, shader{0, 0, 0};
    Vec3 normal{0, 0, 0};
    float depth = 0, alpha = 0, dq = 0;

    void add(const PathSample& ps) {
        alpha += 1;
        albedo += ps.aovs.albedo;
        shader += ps.aovs.shader_albedo;
        dq += ps.aovs.dq;
        normal += ps.normal;
        depth += ps.depth;
    }
    FeatureSums operator-(const FeatureSums& o) const {
        return {albedo - o.albedo, shader - o.shader, normal - o.normal,
                depth - o.depth,   alpha - o.alpha,   dq - o.dq};
    }
};

/// A pixel's sums over the samples it has taken, in sample-index order. The *_even sums are
/// the even-indexed samples' share: with the totals they give the two half buffers the
/// adaptive sampler's error estimate and the denoiser (core/film_denoise.h) read.
struct PixelSums {
    Rgb L{0, 0, 0}, L_even{0, 0, 0};
    FeatureSums features, features_even;
    float finger = -1, id = 0;
    uint32_t n = 0;  // samples taken (finite or dropped): the next sample index
};

struct RenderState {
    int width = 0, height = 0;
    int round = 0;         // index into round_ends(): the round in progress
    float brightness = 0;  // the image's mean pixel brightness after round 0 (adaptive)
    uint64_t rays = 0, invalid_samples = 0;  // counters so far, for the statistics
    std::vector<PixelSums> sums;             // width * height, row-major
    std::vector<uint8_t> active;             // 1: the pixel takes more samples
};

/// What determines a render's image, as (name, value) pairs compared field by field.
using CheckpointKey = std::vector<std::pair<std::string, std::string>>;

/// The key of a job as rendered: its parsed document (which holds the scene, materials,
/// lights, camera, integrator block), the effective render settings (after command-line
/// overrides), forces, skin mode and light strategy. Callers add what else matters (the
/// binary's version, command-line overrides the job does not show).
CheckpointKey checkpoint_key(const Job& job, LightStrategy strategy);

/// Checks, before rendering, that a checkpoint can be written to `path`: not a folder, a
/// folder that exists (or can be created) and is writable. Throws InputError.
void check_checkpoint_path(const std::string& path);

/// Writes the state atomically (core/atomic_file.h). The file is first built in memory:
/// checkpoint_bytes(pixels) plus the key's text.
void write_checkpoint(const std::string& path, const CheckpointKey& key, const RenderState& st);

/// The bytes of a checkpoint of `pixels` pixels, without its key's text: every pixel's sums,
/// its count and its active flag, and the state's fixed fields.
double checkpoint_bytes(double pixels);

/// Reads a checkpoint for a render with settings `rs` (and progressive rounds) and key
/// `expected`. Throws InputError naming the file: not a checkpoint, truncated, corrupt
/// (checksum, values out of range), or "checkpoint was written for a different job (name:
/// A in the checkpoint, B now)".
RenderState read_checkpoint(const std::string& path, const CheckpointKey& expected,
                            const RenderSettings& rs);

/// Throws std::invalid_argument unless `st` fits a progressive render with settings `rs`:
/// sizes, round, values finite, each active pixel's count within its round on a packet
/// boundary. The render loop checks a state handed to it; read_checkpoint turns a failure
/// into an InputError.
void check_render_state(const RenderState& st, const RenderSettings& rs);

}  // namespace blanch
