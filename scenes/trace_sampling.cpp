// Resampling of a force trace at the frame rate; see trace_sampling.h.
#include "scenes/trace_sampling.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>

#include "core/error.h"

namespace blanch {

int trace_frame_count(const ForceTrace& trace, double fps, long max_frames) {
    if (!(fps > 0) || !std::isfinite(fps)) throw std::invalid_argument("fps must be > 0");
    if (trace.records.empty()) return 0;
    const double span_s = trace.records.back().time_s - trace.records.front().time_s;
    // In double: a span of 1e9 s at 30 fps overflowed an int (and read as "0 frames").
    const double frames = 1 + std::floor(span_s * fps + 1e-9);
    if (!(frames <= double(max_frames))) {
        char what[256];
        std::snprintf(what, sizeof what,
                      "the trace spans %g s: %.15g frames at %g fps, more than the limit of %ld "
                      "(--max-frames)",
                      span_s, frames, fps, max_frames);
        throw InputError(trace.path, what);
    }
    return int(frames);
}

std::vector<std::string> trace_joint_names(const ForceTrace& trace) {
    std::set<std::string> names;
    for (const TraceRecord& r : trace.records)
        if (r.pose)
            for (const auto& [name, q] : *r.pose) names.insert(name);
    return {names.begin(), names.end()};
}

bool same_pose(const Pose& a, const Pose& b) {
    if (a.size() != b.size()) return false;
    for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j)
        if (i->first != j->first || i->second.x != j->second.x || i->second.y != j->second.y ||
            i->second.z != j->second.z || i->second.w != j->second.w)
            return false;
    return true;
}

std::vector<FingerContacts> record_contacts(const ForceTrace& trace) {
    const auto& rec = trace.records;
    std::vector<FingerContacts> contact(rec.size());
    for (size_t i = 0; i < rec.size(); ++i)
        for (size_t f = 0; f < kFingers; ++f) {
            contact[i][f].force_n = rec[i].forces_n[f];
            contact[i][f].fields = kContactForce;
        }
    for (size_t f = 0; f < kFingers; ++f) {
        // A field held from the last record that gave it (before the first, that first one's).
        auto hold = [&](ContactField field, auto copy) {
            const TraceRecord* last = nullptr;
            for (const TraceRecord& r : rec)
                if (r.contacts[f].has(field) && !last) last = &r;
            for (size_t i = 0; i < rec.size(); ++i) {
                if (rec[i].contacts[f].has(field)) last = &rec[i];
                if (!last) continue;
                copy(last->contacts[f], contact[i][f]);
                contact[i][f].fields |= field;
            }
        };
        hold(kContactCop, [](const ContactState& a, ContactState& b) { b.cop_mm = a.cop_mm; });
        hold(kContactSpread,
             [](const ContactState& a, ContactState& b) { b.spread_mm = a.spread_mm; });
        hold(kContactDip, [](const ContactState& a, ContactState& b) { b.dip_deg = a.dip_deg; });
    }
    return contact;
}

std::vector<TraceFrame> sample_trace(const ForceTrace& trace,
                                     const std::vector<FingerForces>& filtered, double fps,
                                     const Pose& rest, long max_frames) {
    const auto& rec = trace.records;
    if (filtered.size() != rec.size())
        throw std::invalid_argument("sample_trace: one filtered force per record");
    // Each named joint's rotation at every record, holding the last value (or rest).
    std::vector<std::string> joints = trace_joint_names(trace);
    std::vector<std::vector<Quat>> held(joints.size(), std::vector<Quat>(rec.size()));
    for (size_t j = 0; j < joints.size(); ++j) {
        auto r = rest.find(joints[j]);
        Quat q = r == rest.end() ? Quat() : r->second;
        for (size_t i = 0; i < rec.size(); ++i) {
            if (rec[i].pose) {
                auto it = rec[i].pose->find(joints[j]);
                if (it != rec[i].pose->end()) q = it->second;
            }
            held[j][i] = q;
        }
    }
    // The object's pose at every record, held from the last record that gave it (before the
    // first, that first one's).
    std::vector<std::optional<ObjectPose>> object(rec.size());
    {
        std::optional<ObjectPose> last;
        for (const TraceRecord& r : rec)
            if (r.object_pose && !last) last = r.object_pose;
        for (size_t i = 0; i < rec.size(); ++i) {
            if (rec[i].object_pose) last = rec[i].object_pose;
            object[i] = last;
        }
    }
    const std::vector<FingerContacts> contact = record_contacts(trace);
    const int count = trace_frame_count(trace, fps, max_frames);
    const double t0 = rec.front().time_s;
    std::vector<TraceFrame> frames(size_t(std::max(count, 0)));
    size_t seg = 0;  // records seg, seg + 1 bracket the frame time
    for (int k = 0; k < count; ++k) {
        TraceFrame& f = frames[size_t(k)];
        f.number = k + 1;
        f.time_s = t0 + double(k) / fps;
        while (seg + 1 < rec.size() && rec[seg + 1].time_s <= f.time_s) ++seg;
        size_t a = seg, b = std::min(seg + 1, rec.size() - 1);
        double u = 0;
        if (b != a)
            u = std::clamp((f.time_s - rec[a].time_s) / (rec[b].time_s - rec[a].time_s), 0.0, 1.0);
        f.record = a;
        f.u = u;
        auto lerp = [u](double x, double y) { return u == 0 || x == y ? x : x + u * (y - x); };
        for (size_t i = 0; i < 5; ++i) {
            f.forces_n[i] = filtered[a][i] + u * (filtered[b][i] - filtered[a][i]);
            f.raw_n[i] = rec[a].forces_n[i] + u * (rec[b].forces_n[i] - rec[a].forces_n[i]);
            // Held fields are present at every record from the first that gave them on, and
            // before it the first's value is used, so a and b have the same fields.
            const ContactState &ca = contact[a][i], &cb = contact[b][i];
            ContactState& c = f.contacts[i];
            c.fields = ca.fields | kContactForce;
            c.force_n = f.forces_n[i];
            c.cop_mm = {lerp(ca.cop_mm[0], cb.cop_mm[0]), lerp(ca.cop_mm[1], cb.cop_mm[1])};
            c.spread_mm = lerp(ca.spread_mm, cb.spread_mm);
            c.dip_deg = lerp(ca.dip_deg, cb.dip_deg);
        }
        for (size_t j = 0; j < joints.size(); ++j) {
            const Quat &qa = held[j][a], &qb = held[j][b];
            bool same = qa.x == qb.x && qa.y == qb.y && qa.z == qb.z && qa.w == qb.w;
            // A held joint stays bit-identical, so the frame's pose compares equal.
            f.pose[joints[j]] = u == 0 || same ? qa : slerp(qa, qb, float(u));
        }
        if (object[a])
            f.object_pose = u == 0 || *object[a] == *object[b]
                                ? *object[a]
                                : interpolate(*object[a], *object[b], float(u));
    }
    return frames;
}

}  // namespace blanch
