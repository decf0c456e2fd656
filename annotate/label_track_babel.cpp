// Label tracks as BABEL JSON: sequences keyed by id, with frame_ann / seq_ann segments in seconds.
#include "annotate/label_track_internal.h"

#include <string>

#include "core/text.h"

namespace mogra::label_track_internal {

const Json* Member(const Json& object, const char* key) {
  if (!object.is_object()) return nullptr;
  const auto it = object.find(key);
  return it == object.end() ? nullptr : &*it;
}

// The take of one sequence; see ParseLabelTrack in the header for the order of the rules.
Result<const TakeInfo*> BabelTake(const Context& ctx, const std::string& key, const Json& seq) {
  const Json* feat_p = Member(seq, "feat_p");
  if (feat_p && !feat_p->is_string()) feat_p = nullptr;
  const std::string path = feat_p ? feat_p->get<std::string>() : "";
  const auto& mapping = ctx.options.babel_takes;
  auto mapped = mapping.find(key);
  if (mapped == mapping.end() && feat_p) mapped = mapping.find(path);
  if (mapped != mapping.end()) return ctx.takes.Resolve(mapped->second);
  if (const Json* take = Member(seq, "take")) {
    if (take->is_number_unsigned()) {
      return ctx.takes.Resolve("take:" + std::to_string(take->get<uint64_t>()));
    }
    if (take->is_string()) return ctx.takes.Resolve(take->get<std::string>());
    return MakeError(ErrorCode::kInvalidInput,
                     "expected a take (an id or a name), found " + Found(*take));
  }
  if (!feat_p) {
    return MakeError(ErrorCode::kInvalidInput,
                     "expected a \"take\" or \"feat_p\" member, or a babel_takes mapping");
  }
  std::string stem = path.substr(path.find_last_of("/\\") + 1);  // npos + 1 == 0
  stem = stem.substr(0, stem.find_last_of('.'));
  if (stem.ends_with("_poses")) stem.resize(stem.size() - 6);
  auto take = ctx.takes.ByName(stem);
  if (take) return take;
  return MakeError(take.error().code,
                   take.error().message + " (from feat_p " + Describe(path) + ")");
}

// frame_ann, else the first of frame_anns (the extra files list several annotators).
const Json* Annotation(const Json& seq, const char* single, const char* list) {
  const Json* one = Member(seq, single);
  if (one && !one->is_null()) return one;
  const Json* many = Member(seq, list);
  return many && many->is_array() && !many->empty() ? &(*many)[0] : nullptr;
}

// Nearest frame boundary; exact halves (within 1e-6 frame) round up. See the header.
uint32_t RoundFrame(double frames) {
  const double x = std::clamp(frames, 0.0, kFrameLimit - 1);
  const double below = std::floor(x);
  return static_cast<uint32_t>(x - below >= 0.5 - 1e-6 ? below + 1 : below);
}

// The label chosen by options.babel_label, white space runs turned into '_'.
void ReadBabelSymbol(const Context& ctx, const JsonPositions& pos, const Json& seg, Candidate& c) {
  static constexpr const char* kFields[] = {"proc_label", "raw_label", "act_cat"};
  const char* field = kFields[static_cast<int>(ctx.options.babel_label)];
  const Json* v = Member(seg, field);
  c.symbol_at = v ? pos(*v) : c.at;
  if (v && v->is_array() && !v->empty()) v = &(*v)[0];
  if (!v || !v->is_string()) {
    const std::string found = v ? Found(*v) : "none";
    ctx.problems.Add(c.at, c.symbol_at,
                     "expected a label string for \"" + std::string(field) + "\", found " + found);
    return;
  }
  bool gap = false;
  for (const char ch : v->get<std::string>()) {
    if (IsSpace(ch)) {
      gap = !c.row.symbol.empty();
      continue;
    }
    if (gap) c.row.symbol += '_';
    gap = false;
    c.row.symbol += ch;
  }
  c.has_symbol = true;
}

Result<double> Seconds(const Json* v, const char* name) {
  if (v && v->is_number() && v->get<double>() >= 0) return v->get<double>();
  return MakeError(ErrorCode::kInvalidInput, std::string("expected a time in seconds >= 0 for \"") +
                                                 name + "\", found " + (v ? Found(*v) : "none"));
}

void ReadBabelTimes(const Context& ctx, const JsonPositions& pos, const Json& seg, Candidate& c) {
  const TakeInfo& take = *c.take;
  const Json* start_v = Member(seg, "start_t");
  const Json* end_v = Member(seg, "end_t");
  c.first_at = start_v ? pos(*start_v) : c.at;
  c.end_at = end_v ? pos(*end_v) : c.at;
  const auto start = Seconds(start_v, "start_t");
  const auto end = Seconds(end_v, "end_t");
  if (!start) ctx.problems.Add(c.at, c.first_at, start.error().message);
  if (!end) ctx.problems.Add(c.at, c.end_at, end.error().message);
  if (!start || !end) return;
  if (!(take.frame_time > 0)) {
    ctx.problems.Add(
        c.at, c.at,
        "take " + TakeLabel(take) + " has no frame time: cannot convert seconds to frames");
    return;
  }
  const double duration = take.frames * take.frame_time;
  if (*end > duration + ctx.options.babel_overrun_seconds) {
    ctx.problems.Add(c.at, c.end_at,
                     "expected end_t <= " + Number(duration) + " s (take " + TakeLabel(take) +
                         " has " + std::to_string(take.frames) + " frames of " +
                         Number(take.frame_time) + " s), found " + Number(*end) +
                         ": past the end by more than " +
                         Number(ctx.options.babel_overrun_seconds) + " s");
    return;
  }
  c.row.first = std::min(RoundFrame(*start / take.frame_time), take.frames);
  c.row.end = std::min(RoundFrame(*end / take.frame_time), take.frames);
  c.has_frames = true;
  c.seconds = " (from start_t " + Number(*start) + " s, end_t " + Number(*end) + " s)";
}

void ReadBabelSegment(const Context& ctx, const JsonPositions& pos, const Json& seg,
                      const TakeInfo& take, bool whole, std::vector<Candidate>& rows) {
  Candidate& c = ctx.Start(rows, pos(seg));
  c.take = &take;
  c.has_take = true;
  if (!seg.is_object()) {
    ctx.problems.Add(c.at, c.at, "expected a BABEL segment object, found " + Found(seg));
    return;
  }
  static constexpr const char* kKnown[] = {"start_t", "end_t", "proc_label", "raw_label",
                                           "act_cat"};
  for (auto it = seg.begin(); it != seg.end(); ++it) {
    if (std::find(std::begin(kKnown), std::end(kKnown), it.key()) != std::end(kKnown)) continue;
    if (std::string text = ExtraText(it.value()); !text.empty()) {
      c.row.extras[it.key()] = std::move(text);
    }
  }
  ReadBabelSymbol(ctx, pos, seg, c);
  if (whole) {  // a sequence label: BABEL takes it to span the whole sequence
    c.row.end = take.frames;
    c.has_frames = true;
  } else {
    ReadBabelTimes(ctx, pos, seg, c);
  }
}

void ReadBabelSequence(const Context& ctx, const JsonPositions& pos, const std::string& key,
                       const Json& seq, std::vector<Candidate>& rows) {
  const size_t at = pos(seq);
  if (!seq.is_object()) {
    ctx.problems.Add(at, at, "expected a BABEL sequence object, found " + Found(seq));
    return;
  }
  const auto take = BabelTake(ctx, key, seq);
  if (!take) {
    const bool skip =
        ctx.options.skip_unknown_babel_sequences && take.error().code == ErrorCode::kNotFound;
    if (!skip) ctx.problems.Add(at, at, "sequence " + Describe(key) + ": " + take.error().message);
    return;
  }
  const Json* frame_ann = Annotation(seq, "frame_ann", "frame_anns");
  const Json* ann = frame_ann ? frame_ann : Annotation(seq, "seq_ann", "seq_anns");
  if (!ann) return;  // nothing labelled
  const Json* labels = Member(*ann, "labels");
  if (!labels || !labels->is_array()) {
    ctx.problems.Add(at, pos(*ann),
                     "expected an annotation object with a \"labels\" array, found " +
                         (labels ? Found(*labels) : Found(*ann)));
    return;
  }
  for (const Json& seg : *labels) ReadBabelSegment(ctx, pos, seg, **take, !frame_ann, rows);
}

Status ParseBabel(const Context& ctx, std::vector<Candidate>& rows) {
  auto doc = ParseJson(ctx);
  if (!doc) return doc.error();
  JsonPositions pos;
  MOGRA_TRY(pos.Build(ctx, *doc));
  if (!doc->is_object()) {
    return ctx.problems.Fatal(pos(*doc),
                              "expected an object of BABEL sequences keyed by "
                              "babel_sid, found " +
                                  Found(*doc));
  }
  for (auto it = doc->begin(); it != doc->end(); ++it) {
    ReadBabelSequence(ctx, pos, it.key(), it.value(), rows);
  }
  return Status::Ok();
}

}  // namespace mogra::label_track_internal
