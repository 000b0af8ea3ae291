// Frame-sequence rendering with resume, ranges, contact sheet and MP4; see frame_sequence.h.
#include "renders/frame_sequence.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>

#include "core/atomic_file.h"
#include "core/error.h"
#include "core/file_lock.h"
#include "core/image.h"
#include "core/moved_light.h"
#include "report/contact_sheet.h"
#include "scenes/camera_preset.h"
#include "scenes/trace_sampling.h"

namespace blanch {

// The rigid motion taking camera a's eye and orientation (right, up, forward) to camera b's.
static RigidMotion camera_motion(const CameraParams& a, const CameraParams& b) {
    auto basis = [](const CameraParams& c, Vec3 axes[3]) {
        Vec3 f = normalize(c.at - c.from), r = normalize(cross(f, c.up));
        axes[0] = r;
        axes[1] = cross(r, f);
        axes[2] = f;
    };
    Vec3 ea[3], eb[3];
    basis(a, ea);
    basis(b, eb);
    Mat4 m;  // R = Σ_k eb_k ea_kᵀ
    for (int row = 0; row < 3; ++row)
        for (int col = 0; col < 3; ++col) {
            float v = 0;
            for (int k = 0; k < 3; ++k) v += eb[k][row] * ea[k][col];
            m(row, col) = v;
        }
    return RigidMotion{Quat::from_rotation_matrix(m), a.from, b.from};
}

namespace fs = std::filesystem;

FrameRange parse_frame_range(const std::string& spec, int count) {
    if (spec.empty()) return {1, count};
    int a = 0, b = 0;
    char dash = 0, extra = 0;
    int n = std::sscanf(spec.c_str(), "%d%c%d%c", &a, &dash, &b, &extra);
    if (n == 1)
        b = a;
    else if (n != 3 || dash != '-')
        throw UsageError("--frames: expected A-B (inclusive, from 1) or A, got '" + spec + "'");
    if (a < 1 || b < a) throw UsageError("--frames " + spec + ": need 1 <= A <= B");
    if (b > count)
        throw UsageError("--frames " + spec + ": the sequence has " + std::to_string(count) +
                         " frames (1-" + std::to_string(count) + ")");
    return {a, b};
}

std::string frame_stem(int number) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "frame_%04d", number);
    return buf;
}

bool frame_finished(const std::string& exr_path, int width, int height) {
    std::error_code ec;
    if (!fs::is_regular_file(exr_path, ec) || !fs::is_regular_file(preview_path_for(exr_path), ec))
        return false;
    // The header is enough: write_render renames a complete file into place, so a file under
    // the frame's name is either whole or from another job (another resolution, or not EXR).
    auto in = OIIO::ImageInput::open(exr_path);
    if (!in) return false;
    const OIIO::ImageSpec& spec = in->spec();
    bool ok = std::string(in->format_name()) == "openexr" && spec.width == width &&
              spec.height == height && spec.nchannels >= 3;
    in->close();
    return ok;
}

bool FrameSettings::operator==(const FrameSettings& o) const {
    return width == o.width && height == o.height && spp == o.spp && max_depth == o.max_depth &&
           seed == o.seed && mode == o.mode && job_hash == o.job_hash && frame == o.frame &&
           inputs == o.inputs;
}

FrameSettings frame_settings(const Job& job, const SequenceFrame& f, const InputHashes& inputs) {
    FrameSettings s;
    s.width = job.render.width;
    s.height = job.render.height;
    s.spp = job.render.spp;
    s.max_depth = job.render.max_depth;
    s.seed = job.render.seed;
    s.mode = job.skin_mode_override;
    // FNV-1a of the job file's text: any edit of the job (camera, lights, materials) counts.
    uint64_t h = 0xcbf29ce484222325ULL;
    std::string hashed = job.source ? job.source->text : std::string();
    // A preset given on the command line (`blanch trace --camera-preset`) replaces the file's
    // camera: a frame rendered through another camera is not finished.
    if (job.camera_preset)
        hashed += std::string("\ncamera preset ") + camera_preset_name(*job.camera_preset) + " " +
                  std::to_string(job.camera_preset_fov_deg);
    // So does the studio preset in place of the file's lights (`blanch turntable`'s default).
    if (job.studio_lights) hashed += "\nlights studio";
    for (unsigned char c : hashed) {
        h ^= c;
        h *= 0x100000001b3ULL;
    }
    char hex[17];
    std::snprintf(hex, sizeof hex, "%016llx", (unsigned long long)h);
    s.job_hash = hex;
    std::ostringstream frame;
    frame.precision(9);
    frame << "forces";
    for (float F : f.forces_n) frame << " " << F;
    if (f.contacts)
        for (size_t i = 0; i < f.contacts->size(); ++i) {
            const ContactState& c = (*f.contacts)[i];
            if (c.has(kContactCop))
                frame << "; " << kFingerNames[i] << " cop " << float(c.cop_mm[0]) << " "
                      << float(c.cop_mm[1]);
            if (c.has(kContactSpread))
                frame << "; " << kFingerNames[i] << " spread " << float(c.spread_mm);
            if (c.has(kContactDip)) frame << "; " << kFingerNames[i] << " dip " << float(c.dip_deg);
        }
    for (const auto& [dir, y] : f.skin_coefficients) {
        frame << "; y";
        for (const auto& finger : y)
            for (float v : finger) frame << " " << v;
    }
    // The pose, the held object and the camera the frame's record gives (a trace's joints and
    // object pose; a turntable's camera from the job's, which the job hash covers).
    for (const auto& [joint, q] : f.pose)
        frame << "; " << joint << " " << q.x << " " << q.y << " " << q.z << " " << q.w;
    if (f.object) {
        const HeldObject& o = *f.object;
        const Vec3 p = o.pose.position_m;
        const Quat q = o.pose.rotation;
        frame << "; object " << shape_name(o.shape.type) << " " << o.shape.size_mm.x << " "
              << o.shape.size_mm.y << " " << o.shape.size_mm.z << " " << o.shape.radius_mm << " "
              << o.shape.height_mm << " at " << p.x << " " << p.y << " " << p.z << " " << q.x << " "
              << q.y << " " << q.z << " " << q.w;
    }
    if (f.camera) {
        const CameraParams c = f.camera(CameraParams{});
        frame << "; camera " << c.from.x << " " << c.from.y << " " << c.from.z << " " << c.at.x
              << " " << c.at.y << " " << c.at.z << " " << c.up.x << " " << c.up.y << " " << c.up.z
              << " " << c.fov_deg << " " << c.aperture_radius_m << " " << c.focus_distance_m;
    }
    if (f.lights_follow_camera) frame << "; lights follow the camera";
    frame << "; " << f.caption;
    s.frame = frame.str();
    s.inputs = inputs;
    return s;
}

std::string settings_path_for(const std::string& exr_path) {
    return fs::path(exr_path).replace_extension(".json").string();
}

namespace {

nlohmann::json settings_json(const FrameSettings& s) {
    nlohmann::json inputs = nlohmann::json::object();
    for (const auto& [name, hash] : s.inputs) inputs[name] = hash;
    return {{"width", s.width},       {"height", s.height},       {"spp", s.spp},
            {"seed", s.seed},         {"max_depth", s.max_depth}, {"mode", s.mode},
            {"job_hash", s.job_hash}, {"frame", s.frame},         {"inputs", inputs}};
}

}  // namespace

std::string settings_change(const std::string& exr_path, const FrameSettings& want) {
    const std::string path = settings_path_for(exr_path);
    std::error_code ec;
    if (!fs::is_regular_file(path, ec)) return "no recorded settings";
    nlohmann::json have = nlohmann::json::parse(read_text_file(path), nullptr, false);
    if (!have.is_object()) return "unreadable " + fs::path(path).filename().string();
    const nlohmann::json w = settings_json(want);
    std::string changes;
    for (const auto& [key, value] : w.items()) {
        if (have.contains(key) && have[key] == value) continue;
        if (key == "inputs") {
            InputHashes was;
            if (have.contains(key) && have[key].is_object())
                for (const auto& [name, hash] : have[key].items())
                    if (hash.is_string()) was.emplace_back(name, hash.get<std::string>());
            const std::string c = input_changes(was, want.inputs);
            changes += (changes.empty() ? "" : ", ") + (c.empty() ? "the inputs changed" : c);
            continue;
        }
        std::string from = have.contains(key) ? have[key].dump() : "none";
        std::string to = value.dump();
        if (key == "job_hash") from = "", to = "";
        std::string c = key == "job_hash"                    ? "the job file changed"
                        : key == "frame"                     ? "the frame's forces or pose changed"
                        : key == "mode" && want.mode.empty() ? "mode " + from + " -> the job's"
                                                             : key + " " + from + " -> " + to;
        changes += (changes.empty() ? "" : ", ") + c;
    }
    if (!changes.empty()) return changes;
    // The EXR and PNG must be the ones the sidecar was written with (a set is replaced under
    // the folder's lock, but a file copied in or edited by hand is not a finished frame).
    auto hash_of = [&](const char* key) {
        return have.contains(key) && have[key].is_string() ? have[key].get<std::string>() : "";
    };
    if (hash_of("exr_hash") != file_content_hash(exr_path) ||
        hash_of("png_hash") != file_content_hash(preview_path_for(exr_path)))
        return "its EXR or PNG is not the one its settings were recorded with";
    return "";
}

std::string sequence_lock_path(const std::string& dir) {
    return (fs::path(dir) / ".frames.lock").string();
}

void write_frame(const std::string& exr_path, const Image& film, const FrameSettings& settings) {
    // The set is written under temporary names, hashed, then renamed into place and its sidecar
    // written under the folder's lock: two runs finishing one frame at once leave one run's set.
    const std::string tmp_exr = temporary_path_for(exr_path), tmp_png = preview_path_for(tmp_exr);
    try {
        write_render(tmp_exr, film);
        nlohmann::json sidecar = settings_json(settings);
        sidecar["exr_hash"] = file_content_hash(tmp_exr);
        sidecar["png_hash"] = file_content_hash(tmp_png);
        const std::string text = sidecar.dump(2) + "\n";
        FileLock lock(sequence_lock_path(fs::path(exr_path).parent_path().string()));
        fs::rename(tmp_png, preview_path_for(exr_path));
        fs::rename(tmp_exr, exr_path);
        write_text_file(settings_path_for(exr_path), text);
    } catch (...) {
        std::error_code ec;
        fs::remove(tmp_exr, ec);
        fs::remove(tmp_png, ec);
        throw;
    }
}

// ffmpeg options that make the MP4 a function of the frames alone: x264 on one thread (its
// frame threads, as many as the machine has cores by default, change the bitstream), the
// colour conversion without CPU-specific rounding, and no version strings or metadata, so a
// farm's gather and a local run with the same ffmpeg write the same bytes.
const char* const kDeterministicEncode =
    "-c:v libx264 -threads 1 -sws_flags +accurate_rnd+bitexact -flags:v +bitexact "
    "-fflags +bitexact -map_metadata -1 ";

std::string find_ffmpeg() {
    const char* path = std::getenv("PATH");
    std::stringstream ss(path ? path : "");
    std::string dir;
    while (std::getline(ss, dir, ':')) {
        if (dir.empty()) continue;
        fs::path p = fs::path(dir) / "ffmpeg";
        if (::access(p.c_str(), X_OK) == 0) return p.string();
    }
    return "";
}

namespace {

/// "3, 5-7" for {3, 5, 6, 7}.
std::string list_ranges(const std::vector<int>& v) {
    std::string s;
    for (size_t i = 0; i < v.size();) {
        size_t j = i;
        while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
        s += (s.empty() ? "" : ", ") + std::to_string(v[i]);
        if (j > i) s += "-" + std::to_string(v[j]);
        i = j + 1;
    }
    return s.empty() ? "none" : s;
}

std::string shell_quote(const std::string& s) {
    std::string out = "'";
    for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
}

std::string sequence_path(const SequenceOptions& o, int number, const char* ext) {
    return (fs::path(o.dir) / (frame_stem(number) + ext)).string();
}

void write_sheet(const std::vector<SequenceFrame>& frames, const std::vector<int>& finished,
                 const SequenceOptions& o, SequenceReport& report) {
    if (finished.empty()) return;
    std::vector<SheetTile> tiles;
    for (int n : finished) {
        const SequenceFrame& f = frames[size_t(n - 1)];
        Image png = read_image(sequence_path(o, n, ".png"), false);
        tiles.push_back({std::move(png), frame_stem(n).substr(6) + "  " + f.caption});
    }
    int columns = std::clamp(int(std::ceil(std::sqrt(double(tiles.size())))), 1, 10);
    int tile_width = tiles.size() <= 36 ? 240 : tiles.size() <= 100 ? 200 : 160;
    report.sheet_path = (fs::path(o.dir) / "sheet.png").string();
    write_png(report.sheet_path, make_contact_sheet(tiles, columns, tile_width), false);
}

void remove_file(const fs::path& p, SequenceReport& report) {
    std::error_code ec;
    if (fs::remove(p, ec)) report.removed.push_back(p.filename().string());
}

// What an earlier run left that the current settings do not make: the frames past the end of
// a shorter sequence (the MP4 would take them in), and a sheet without any finished frame.
void remove_stale_outputs(int frame_count, bool no_frame_finished, const SequenceOptions& o,
                          SequenceReport& report) {
    FileLock lock(sequence_lock_path(o.dir));
    std::error_code ec;
    std::vector<fs::path> past_end;
    for (const fs::directory_entry& e : fs::directory_iterator(o.dir, ec)) {
        const std::string name = e.path().filename().string();
        int number = 0;
        char ext[8] = {};
        if (std::sscanf(name.c_str(), "frame_%d.%7s", &number, ext) == 2 && number > frame_count &&
            name == frame_stem(number) + "." + ext)
            past_end.push_back(e.path());
    }
    std::sort(past_end.begin(), past_end.end());
    for (const fs::path& p : past_end) remove_file(p, report);
    if (no_frame_finished) remove_file(fs::path(o.dir) / "sheet.png", report);
}

void write_video(int frame_count, int finished, const SequenceOptions& o, SequenceReport& report) {
    if (finished < frame_count) {
        report.video_note = "no MP4 yet: " + std::to_string(frame_count - finished) + " of " +
                            std::to_string(frame_count) +
                            " frames are not finished (the run that finishes the last one "
                            "writes it)";
        return;
    }
    std::string ffmpeg = find_ffmpeg();
    if (ffmpeg.empty()) {
        report.video_note =
            "no MP4: ffmpeg is not on PATH (apt-get install ffmpeg); the frames and sheet are "
            "written";
        return;
    }
    std::string out = (fs::path(o.dir) / o.video_name).string();
    char fps[32];
    std::snprintf(fps, sizeof fps, "%.6g", o.fps);
    write_atomically(out, [&](const std::string& tmp) {
        std::string cmd = shell_quote(ffmpeg) + " -nostdin -y -loglevel error -framerate " + fps +
                          " -start_number 1 -i " +
                          shell_quote((fs::path(o.dir) / "frame_%04d.png").string()) +
                          " -pix_fmt yuv420p -vf 'pad=ceil(iw/2)*2:ceil(ih/2)*2' " +
                          kDeterministicEncode + shell_quote(tmp);
        int rc = std::system(cmd.c_str());
        if (rc != 0) throw std::runtime_error("ffmpeg failed (" + cmd + ")");
    });
    report.video_path = out;
}

}  // namespace

std::string sequence_summary(const std::string& dir, int frame_count, const SequenceReport& r) {
    std::ostringstream s;
    s << "rendered frames " << list_ranges(r.rendered) << " (" << r.rendered.size();
    if (!r.stale.empty()) s << "; " << list_ranges(r.stale) << " again, with changed settings";
    s << "), skipped " << r.skipped.size() << " already finished; " << r.finished << " of "
      << frame_count << " frames finished in " << dir << "\n";
    if (!r.sheet_path.empty()) s << "  wrote " << r.sheet_path << "\n";
    if (!r.video_path.empty()) s << "  wrote " << r.video_path << "\n";
    if (!r.removed.empty()) {
        s << "  removed what the current settings do not make:";
        for (const std::string& n : r.removed) s << " " << n;
        s << "\n";
    }
    return s.str();
}

namespace {

// The frames of the range to render, each with why ("not finished", or the settings that
// changed), and those already finished with this run's settings.
struct FramePlan {
    std::vector<int> todo;
    std::vector<std::string> reasons;  // one per todo frame
    std::vector<int> skipped;
};

// "" when frame n is finished with this run's settings; else why it must be rendered.
std::string why_render(const Job& job, const std::vector<SequenceFrame>& frames,
                       const InputHashes& inputs, const SequenceOptions& o, int n) {
    std::optional<FileLock> lock;  // another run's set is not read half replaced
    if (fs::is_directory(o.dir)) lock.emplace(sequence_lock_path(o.dir));
    if (!frame_finished(sequence_path(o, n, ".exr"), job.render.width, job.render.height))
        return "not finished";
    return settings_change(sequence_path(o, n, ".exr"),
                           frame_settings(job, frames[size_t(n - 1)], inputs));
}

FramePlan plan_frames(const Job& job, const std::vector<SequenceFrame>& frames,
                      const InputHashes& inputs, const SequenceOptions& o) {
    FramePlan plan;
    for (int n = o.range.first; n <= o.range.last; ++n) {
        std::string why = why_render(job, frames, inputs, o, n);
        if (why.empty()) {
            plan.skipped.push_back(n);
        } else {
            plan.todo.push_back(n);
            plan.reasons.push_back(why);
        }
    }
    return plan;
}

// --dry-run: each frame of the range, whether it would be rendered and why.
void log_dry_run(const std::vector<SequenceFrame>& frames, const SequenceOptions& o,
                 const FramePlan& plan, std::ostream& log) {
    for (int n = o.range.first; n <= o.range.last; ++n) {
        auto it = std::find(plan.todo.begin(), plan.todo.end(), n);
        std::string state = "done     ";
        if (it != plan.todo.end()) {
            const std::string& why = plan.reasons[size_t(it - plan.todo.begin())];
            state = why == "not finished" ? "to render" : "to render (" + why + ")";
        }
        log << frame_stem(n) << "  " << state << "  " << frames[size_t(n - 1)].caption << "\n";
    }
    log << plan.todo.size() << " to render, " << plan.skipped.size() << " already done, in "
        << o.dir << "\n";
}

// The job of one frame: its forces, contact states and skin coefficients.
Job frame_job(const Job& job, const SequenceFrame& f) {
    Job jf = job;
    jf.forces_n = f.forces_n;
    if (f.contacts) {
        jf.contacts = *f.contacts;
    } else {
        for (size_t i = 0; i < jf.contacts.size(); ++i) jf.contacts[i].force_n = f.forces_n[i];
    }
    jf.skin_coefficients = f.skin_coefficients;
    return jf;
}

bool same_contacts(const FingerContacts& a, const FingerContacts& b) {
    for (size_t i = 0; i < a.size(); ++i)
        if (a[i].fields != b[i].fields || a[i].force_n != b[i].force_n ||
            a[i].cop_mm != b[i].cop_mm || a[i].spread_mm != b[i].spread_mm ||
            a[i].dip_deg != b[i].dip_deg)
            return false;
    return true;
}

// The scene reused from frame to frame: built again only when the pose or the held object
// changes, its materials made again only when the forces, contact states or coefficients
// they were made for change; the camera and lights are the frame's.
class FrameScene {
  public:
    FrameScene(const GltfAsset& asset, int width, int height)
        : asset_(asset), width_(width), height_(height) {}

    Scene& for_frame(const Job& jf, const SequenceFrame& f, SequenceReport& report) {
        const bool same_object =
            object_.has_value() == f.object.has_value() &&
            (!f.object || (object_->shape == f.object->shape && object_->pose == f.object->pose));
        if (!scene_ || !same_pose(pose_, f.pose) || !same_object) {
            scene_.emplace(build_scene(jf, asset_, f.pose, f.object));
            job_camera_ = scene_->camera.params();
            job_lights_ = scene_->lights;
            pose_ = f.pose;
            object_ = f.object;
            remember_materials(jf, f);
            ++report.scene_builds;
        } else if (forces_ != f.forces_n || !same_contacts(contacts_, jf.contacts) ||
                   coefficients_ != jf.skin_coefficients) {
            scene_->materials = create_scene_materials(jf, asset_, f.object.has_value());
            remember_materials(jf, f);
        }
        const CameraParams cam = f.camera ? f.camera(job_camera_) : job_camera_;
        scene_->camera = Camera(cam, width_, height_);
        scene_->lights = job_lights_;
        if (f.lights_follow_camera) {
            const RigidMotion m = camera_motion(job_camera_, cam);
            for (auto& light : scene_->lights) light = std::make_shared<MovedLight>(light, m);
        }
        return *scene_;
    }

  private:
    void remember_materials(const Job& jf, const SequenceFrame& f) {
        forces_ = f.forces_n;
        contacts_ = jf.contacts;
        coefficients_ = jf.skin_coefficients;
    }

    const GltfAsset& asset_;
    const int width_, height_;
    std::optional<Scene> scene_;
    CameraParams job_camera_;
    std::vector<std::shared_ptr<const Light>> job_lights_;
    Pose pose_;
    std::optional<HeldObject> object_;
    FingerForces forces_{};
    FingerContacts contacts_{};
    std::map<std::string, FingerCoefficients> coefficients_;
};

}  // namespace

SequenceReport render_sequence(const Job& job, const GltfAsset& asset,
                               const std::vector<SequenceFrame>& frames, const SequenceOptions& o,
                               std::ostream& log) {
    SequenceReport report;
    for (size_t i = 0; i < frames.size(); ++i)
        if (frames[i].number != int(i + 1))
            throw std::invalid_argument("render_sequence: frames must be numbered 1..N");
    const InputHashes inputs = hash_job_inputs(job);
    const FramePlan plan = plan_frames(job, frames, inputs, o);
    report.skipped = plan.skipped;
    if (o.dry_run) {
        report.rendered = plan.todo;
        log_dry_run(frames, o, plan, log);
        return report;
    }

    fs::create_directories(o.dir);
    // On a terminal each frame shows its live progress bar; in a log (stderr not a terminal)
    // only the one line per frame below, with k/N and the elapsed time.
    const bool tty = isatty(STDERR_FILENO) == 1;
    const auto run_start = std::chrono::steady_clock::now();
    FrameScene frame_scene(asset, job.render.width, job.render.height);
    const std::vector<int>& todo = plan.todo;
    for (size_t k = 0; k < todo.size(); ++k) {
        const int n = todo[k];
        const SequenceFrame& f = frames[size_t(n - 1)];
        std::string exr = sequence_path(o, n, ".exr");
        if (plan.reasons[k] != "not finished") {
            report.stale.push_back(n);
            log << frame_stem(n) << ": rendering again: " << plan.reasons[k] << "\n";
        }
        auto start = std::chrono::steady_clock::now();
        const Job jf = frame_job(job, f);
        Scene& scene = frame_scene.for_frame(jf, f, report);
        char counter[48];
        std::snprintf(counter, sizeof counter, "frame %zu/%zu", k + 1, todo.size());
        RenderOptions ro = o.render;
        ro.label = std::string(counter) + " " + frame_stem(n);
        if (!tty) ro.quiet = true;
        RenderResult r = render_image(scene, jf.render, ro);
        write_frame(exr, r.film, frame_settings(job, f, inputs));
        report.rendered.push_back(n);
        auto now = std::chrono::steady_clock::now();
        double s = std::chrono::duration<double>(now - start).count();
        double elapsed = std::chrono::duration<double>(now - run_start).count();
        double eta = elapsed / double(k + 1) * double(todo.size() - k - 1);
        char line[160];
        std::snprintf(line, sizeof line, "%s %s rendered in %.2f s; elapsed %.1f s, ETA %.1f s",
                      counter, frame_stem(n).c_str(), s, elapsed, eta);
        log << line << "  " << f.caption << "\n";
    }
    if (!report.skipped.empty())
        log << report.skipped.size() << " frames of " << o.range.first << "-" << o.range.last
            << " were already finished and skipped\n";

    std::vector<int> done;
    for (const SequenceFrame& f : frames)
        if (o.range.contains(f.number) || why_render(job, frames, inputs, o, f.number).empty())
            done.push_back(f.number);
    report.finished = int(done.size());
    remove_stale_outputs(int(frames.size()), done.empty(), o, report);
    write_sheet(frames, done, o, report);
    write_video(int(frames.size()), report.finished, o, report);
    if (report.video_path.empty()) remove_file(fs::path(o.dir) / o.video_name, report);
    return report;
}

}  // namespace blanch
