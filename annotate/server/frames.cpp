// GET /api/takes/:id/frames: a take's global joint positions or channel values as float32,
// streamed in blocks of frames (docs/annotator.md).
#include <algorithm>
#include <cstdio>
#include <glm/vec3.hpp>
#include <string>
#include <vector>

#include "annotate/server/server_impl.h"
#include "core/fk.h"

namespace mogra {

using namespace annotate_http;

// Frames as float32, frame-major. With ?first=&end= the body is that range; without, the
// resource is the whole take and httplib serves Range requests from the content provider, which
// loads and computes only the frames the requested bytes cover.
Result<std::vector<float>> AnnotateServer::Impl::LoadFrames(int64_t take_id, bool positions,
                                                            uint32_t first, uint32_t end) {
  std::vector<float> values;
  if (end <= first) return values;
  auto loaded = library.LoadTake(take_id, first, end);
  if (!loaded) return loaded.error();
  const Motion& motion = loaded->motion;
  const uint32_t n = motion.frame_count();
  if (!positions) {
    values.assign(motion.values().begin(), motion.values().end());
    return values;
  }
  const uint32_t joints = loaded->skeleton.joint_count();
  std::vector<glm::vec3> global(static_cast<size_t>(n) * joints);
  ComputeGlobalPoses(loaded->skeleton, motion, 0, n, global, {});
  values.resize(global.size() * 3);
  for (size_t i = 0; i < global.size(); ++i) {
    values[i * 3] = global[i].x;
    values[i * 3 + 1] = global[i].y;
    values[i * 3 + 2] = global[i].z;
  }
  return values;
}

void AnnotateServer::Impl::Frames(const httplib::Request& req, httplib::Response& res) {
  auto id = PathId(req);
  std::lock_guard lock(mutex);
  if (!id) return SendError(res, {404, "no such take"});
  auto take = library.GetTake(*id);
  if (!take) return SendError(res, FromError(take.error()));
  const std::string kind = req.has_param("kind") ? req.get_param_value("kind") : "positions";
  if (kind != "positions" && kind != "channels") {
    return SendError(res, {400, "kind must be 'positions' or 'channels'"});
  }
  const bool positions = kind == "positions";
  const uint32_t stride =
      positions ? take->joint_count * 3 : take->channel_count;  // floats a frame
  const uint64_t frame_bytes = uint64_t{stride} * 4;
  const uint32_t total_frames = take->frames;
  int64_t first = 0, end = total_frames;
  const bool ranged_query = req.has_param("first") || req.has_param("end");
  if (req.has_param("first")) {
    auto v = ParseInt(req.get_param_value("first"));
    if (!v || *v < 0 || *v > total_frames) {
      return SendError(
          res, {400, "first must be an integer in [0, " + std::to_string(total_frames) + "]"});
    }
    first = *v;
  }
  if (req.has_param("end")) {
    auto v = ParseInt(req.get_param_value("end"));
    if (!v || *v < first || *v > total_frames) {
      return SendError(
          res, {400, "end must be an integer in [first, " + std::to_string(total_frames) + "]"});
    }
    end = *v;
  }
  res.set_header("Accept-Ranges", "bytes");
  res.set_header("X-Mogra-First", std::to_string(first));
  res.set_header("X-Mogra-Frames", std::to_string(end - first));
  res.set_header("X-Mogra-Total-Frames", std::to_string(total_frames));
  res.set_header("X-Mogra-Floats-Per-Frame", std::to_string(stride));
  res.set_header("X-Mogra-Frame-Bytes", std::to_string(frame_bytes));
  char frame_time[32];
  std::snprintf(frame_time, sizeof frame_time, "%.9g", take->frame_time);
  res.set_header("X-Mogra-Frame-Time", frame_time);
  if (ranged_query) {
    auto values =
        LoadFrames(*id, positions, static_cast<uint32_t>(first), static_cast<uint32_t>(end));
    if (!values) return SendError(res, FromError(values.error()));
    res.set_content(std::string(reinterpret_cast<const char*>(values->data()), values->size() * 4),
                    "application/octet-stream");
    return;
  }
  // httplib cuts the byte range from the provider's resource but does not clamp a range that
  // ends past it; such ranges (and several ranges at once) are refused here.
  if (req.has_header("Range")) {
    const std::string range = req.get_header_value("Range");
    const uint64_t total = frame_bytes * total_frames;
    bool ok = range.rfind("bytes=", 0) == 0 && range.find(',') == std::string::npos;
    if (ok) {
      const std::string spec = range.substr(6);
      const size_t dash = spec.find('-');
      ok = dash != std::string::npos;
      if (ok && dash > 0) {
        auto a = ParseInt(spec.substr(0, dash));
        ok = a && *a >= 0 && static_cast<uint64_t>(*a) < total;
        if (ok && dash + 1 < spec.size()) {
          auto b = ParseInt(spec.substr(dash + 1));
          ok = b && *b >= *a && static_cast<uint64_t>(*b) < total;
        }
      } else if (ok) {
        auto b = ParseInt(spec.substr(1));
        ok = b && *b > 0;
      }
    }
    if (!ok) {
      const std::string message = "unsatisfiable range '" + range +
                                  "': give one range bytes=a-b within the take's " +
                                  std::to_string(total) + " bytes";
      res.set_header("X-Mogra-Error", message);
      res.set_header("Content-Range", "bytes */" + std::to_string(total));
      return SendError(res, {416, message});
    }
  }
  const int64_t take_id = *id;
  res.set_content_provider(
      frame_bytes * total_frames, "application/octet-stream",
      [this, take_id, positions, frame_bytes](size_t offset, size_t length,
                                              httplib::DataSink& sink) {
        // Blocks of frames, so that a whole 10-minute take streams with bounded memory.
        constexpr uint32_t kBlock = 1024;
        size_t done = 0;
        while (done < length) {
          const uint64_t at = offset + done;
          const uint32_t f0 = static_cast<uint32_t>(at / frame_bytes);
          const uint64_t last_byte =
              std::min<uint64_t>(offset + length, (uint64_t{f0} + kBlock) * frame_bytes) - 1;
          const uint32_t f1 = static_cast<uint32_t>(last_byte / frame_bytes + 1);
          Result<std::vector<float>> values = std::vector<float>{};
          {
            std::lock_guard provider_lock(mutex);
            values = LoadFrames(take_id, positions, f0, f1);
          }
          if (!values) return false;
          const size_t skip = at - f0 * frame_bytes;
          const size_t n = last_byte + 1 - at;
          if (!sink.write(reinterpret_cast<const char*>(values->data()) + skip, n)) return false;
          done += n;
        }
        return true;
      });
}

}  // namespace mogra
