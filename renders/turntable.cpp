// Turntable sequences: an orbiting camera over one scene; see turntable.h.
#include "renders/turntable.h"

#include <cstdio>

#include "core/error.h"
#include "core/transform.h"
#include "scenes/scene.h"

namespace blanch {

CameraParams orbit_camera(const CameraParams& base, int number, int count) {
    double angle_rad = 2.0 * double(kPi) * double(number - 1) / double(count);
    Quat r = Quat::from_axis_angle(base.up, float(angle_rad));
    CameraParams c = base;
    c.from = base.at + r.rotate(base.from - base.at);
    c.up = r.rotate(base.up);
    return c;
}

SequenceReport render_turntable(const Job& job, const TurntableOptions& o, std::ostream& log) {
    if (o.count < 1 || o.count > 100000) throw UsageError("--count must be in 1..100000");
    if (!(o.fps > 0) || o.fps > 10000) throw UsageError("--fps must be in (0, 10000]");
    std::vector<SequenceFrame> frames;
    for (int n = 1; n <= o.count; ++n) {
        char caption[32];
        std::snprintf(caption, sizeof caption, "%.1f deg", 360.0 * (n - 1) / o.count);
        SequenceFrame f;
        f.number = n;
        f.forces_n = job.forces_n;
        f.camera = [n, count = o.count](const CameraParams& base) {
            return orbit_camera(base, n, count);
        };
        f.caption = caption;
        f.lights_follow_camera = o.lights_orbit;
        frames.push_back(std::move(f));
    }
    SequenceOptions so;
    so.dir = o.dir;
    so.range = parse_frame_range(o.frames, o.count);
    so.dry_run = o.dry_run;
    so.fps = o.fps;
    so.video_name = "turntable.mp4";
    so.render = o.render;
    GltfAsset asset = load_scene_asset(job);
    return render_sequence(job, asset, frames, so, log);
}

}  // namespace blanch
