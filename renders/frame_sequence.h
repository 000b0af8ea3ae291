// An image sequence rendered frame by frame, shared by `blanch trace` and `blanch turntable`:
// frames named by number (frame_0001.exr + .png in one folder) with the settings each was
// rendered with beside it (frame_0001.json: resolution, spp, seed, max depth, skin mode, a
// hash of the job text, the content hash of every input file the render reads
// (scenes/job_inputs.h), the frame's record: forces, contact state, pose, held object, camera;
// and the content hashes of the frame's EXR and PNG). A frame is finished when its EXR reads
// back at the expected size, its EXR and PNG hash to its sidecar's and its recorded settings
// equal the run's; a frame rendered with other settings or inputs is rendered again, and the
// log says what changed ("../models/default/eigen.exr changed"). A run skips finished frames:
// a killed run resumes where it stopped, and a render farm can split the sequence into
// --frames ranges. Runs sharing a folder (overlapping ranges) serialise the replacing of a
// frame's three files on the folder's lock file (.frames.lock), so each frame's EXR, PNG and
// sidecar come from one run. Progress: "frame k/N" of the frames this run renders, with
// elapsed time and the sequence's ETA, one line per frame. The scene is
// re-skinned and re-refined only when a frame's pose (or held object) differs from the previous
// frame's; a change of force alone swaps the materials, a change of camera only the camera. After
// the range, a contact sheet of every finished frame, and an MP4 (ffmpeg, when on PATH) once all
// frames of the sequence are finished. What the current settings do not make is removed: an
// MP4 while any frame is unfinished (or rendered with other settings), frames numbered past the
// sequence's end, a sheet when no frame is finished.
#pragma once
#include <functional>
#include <iosfwd>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "geometry/skinning.h"
#include "renders/render_image.h"
#include "scenes/held_object.h"
#include "scenes/job.h"
#include "scenes/job_inputs.h"

namespace blanch {

/// Inclusive 1-based frame range.
struct FrameRange {
    int first = 1, last = 0;
    int size() const { return last >= first ? last - first + 1 : 0; }
    bool contains(int n) const { return n >= first && n <= last; }
};

/// "A-B" (inclusive), "A" (one frame), or "" (all) for a sequence of `count` frames. Throws
/// UsageError for a malformed range or one outside 1..count.
FrameRange parse_frame_range(const std::string& spec, int count);

/// "frame_0001" (at least four digits).
std::string frame_stem(int number);

/// True if `exr_path` is an OpenEXR of width x height (its header) and its PNG preview exists.
bool frame_finished(const std::string& exr_path, int width, int height);

struct SequenceFrame {
    int number = 1;
    FingerForces forces_n{};
    Pose pose;
    std::optional<HeldObject> object;  // the held object of a simulated grasp, if any
    /// The camera of this frame from the scene's own (the job's) camera; none: unchanged.
    std::function<CameraParams(const CameraParams&)> camera;
    std::string caption;  // a short description (time, forces, angle) for sheets and lists
    /// Move the scene's lights with the camera: the rigid motion that takes the job camera's
    /// eye and orientation to this frame's is applied to every light (core/moved_light.h).
    bool lights_follow_camera = false;
    /// Each finger's full contact state (a trace's CoP, spread and DIP; force_n = forces_n);
    /// none: the job's contact state at forces_n.
    std::optional<FingerContacts> contacts = std::nullopt;
    /// Per skin model folder, the coefficients to render with (a trace's filtered PCA
    /// coordinates, Job::skin_coefficients); empty: each skin evaluates its model.
    std::map<std::string, FingerCoefficients> skin_coefficients = {};
};

/// What a frame was rendered with (its .json sidecar).
struct FrameSettings {
    int width = 0, height = 0, spp = 0, max_depth = 0;
    uint32_t seed = 0;
    std::string mode;      // the --mode override, "" for the job's own
    std::string job_hash;  // of the job file's text, hex
    std::string frame;     // the frame's record: forces, contact state, pose, object, camera
    InputHashes inputs;    // the content of every file the render reads (scenes/job_inputs.h)
    bool operator==(const FrameSettings& o) const;
};

/// The settings of frame `f` of `job` as the run would render it, reading inputs `inputs`
/// (hash_job_inputs(job), hashed once per run).
FrameSettings frame_settings(const Job& job, const SequenceFrame& f, const InputHashes& inputs);
/// The sidecar path of a frame's EXR ("dir/frame_0001.exr" -> "dir/frame_0001.json").
std::string settings_path_for(const std::string& exr_path);
/// "" if the settings recorded beside `exr_path` equal `want`; else why not, for the log
/// ("spp 16 -> 4", "../models/default/eigen.exr changed", "no recorded settings").
std::string settings_change(const std::string& exr_path, const FrameSettings& want);

/// The lock file of a sequence folder ("dir/.frames.lock", core/file_lock.h).
std::string sequence_lock_path(const std::string& dir);

/// Writes a finished frame: EXR + PNG preview + sidecar (`settings` and the content hashes of
/// the EXR and PNG), each under a temporary name first, renamed into place under the
/// folder's lock. A frame is finished only while its EXR and PNG hash to its sidecar's.
void write_frame(const std::string& exr_path, const Image& film, const FrameSettings& settings);

struct SequenceOptions {
    std::string dir;
    FrameRange range;      // which frames this run renders
    bool dry_run = false;  // list the frames of the range and their state only
    double fps = 30;       // for the MP4
    std::string video_name = "sequence.mp4";
    RenderOptions render;
};

struct SequenceReport {
    std::vector<int> rendered, skipped;  // frame numbers of this run's range
    std::vector<int> stale;              // of rendered: finished with other settings
    int finished = 0;                    // frames of the whole sequence finished on disk
    int scene_builds = 0;                // full skin + refine + BVH builds
    std::string sheet_path, video_path;  // empty when not written
    std::string video_note;              // why there is no MP4, if there is none
    // Files of an earlier run removed as stale (file names in the folder): frames past the
    // sequence's end, the MP4 when not every frame is finished with the current settings,
    // the sheet when none is.
    std::vector<std::string> removed;
};

/// Renders the frames of `frames` (the whole sequence, numbers 1..N) that lie in the range
/// and are not finished, writing progress lines to `log`; then the sheet and the MP4.
SequenceReport render_sequence(const Job& job, const GltfAsset& asset,
                               const std::vector<SequenceFrame>& frames,
                               const SequenceOptions& options, std::ostream& log);

/// What a run did, for the command's closing lines: "rendered frames 3, 5-7 (4); skipped 2
/// finished; 10 of 12 frames finished in DIR; wrote sheet.png ...".
std::string sequence_summary(const std::string& dir, int frame_count, const SequenceReport& report);

/// The ffmpeg executable on PATH, or empty.
std::string find_ffmpeg();

}  // namespace blanch
