// WriteSynthesis and ReadSynthesisState: the files of a synthesis run.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include <nlohmann/json.hpp>

#include "core/file_io.h"
#include "core/fk.h"
#include "core/json_nesting.h"
#include "grammars/earley.h"
#include "grammars/parse_tree.h"
#include "grammars/parse_tree_json.h"
#include "importers/bvh_writer.h"
#include "importers/gltf_writer.h"
#include "synth/actions_json.h"
#include "synth/contact_sheet.h"
#include "synth/court_svg.h"
#include "synth/player_colours.h"
#include "synth/synthesis.h"
#include "synth/weights_json.h"

namespace mogra {
namespace {

using nlohmann::json;

json TermsJson(const EnergyTerms& t) {
  return {{"g_user", t.user},     {"g_extra", t.extra},
          {"rules", t.rules},     {"synch", t.synch},
          {"g_smooth", t.smooth}, {"g_collision", t.collision},
          {"g_effort", t.effort}, {"g_tail", t.tail},
          {"g_defend", t.defend}, {"total_neg_log_p", t.total()}};
}

// Millimetres are plenty for a ball position; halves the size of report.json.
double Millimetres(float metres) {
  return std::round(metres * 1000.0) / 1000.0;
}

json FlightsJson(const std::vector<BallFlight>& flights) {
  json out = json::array();
  for (const BallFlight& f : flights) {
    json flight = {{"from", f.from},
                   {"to", f.to},
                   {"release_frame", f.release_frame},
                   {"arrive_frame", f.catch_frame}};
    if (f.bounce_frame >= 0) flight["bounce_frame"] = f.bounce_frame;
    out.push_back(flight);
  }
  return out;
}

json BallEventsJson(const std::vector<BallEvent>& events) {
  json out = json::array();
  for (const BallEvent& e : events) {
    json event = {{"kind", e.kind}, {"frame", e.frame}};
    if (!e.player.empty()) event["player"] = e.player;
    if (e.hand_distance_m >= 0) event["hand_distance_m"] = e.hand_distance_m;
    out.push_back(event);
  }
  return out;
}

json BallJson(const BallTrack& ball, const std::vector<CharacterProblem>& players) {
  json track = json::array(), holder = json::array();
  for (const glm::vec3& p : ball.position)
    track.push_back({Millimetres(p.x), Millimetres(p.y), Millimetres(p.z)});
  for (int32_t h : ball.holder)
    holder.push_back(h >= 0 ? json(players[static_cast<size_t>(h)].id) : json(nullptr));
  return {{"radius_m", kBallRadius},
          {"flights", FlightsJson(ball.flights)},
          {"events", BallEventsJson(ball.events)},
          {"max_hand_distance_m", ball.max_hand_distance_m},
          {"max_body_penetration_m", ball.max_body_penetration_m},
          {"body_penetration_at", ball.penetration_where},
          {"position", track},
          {"holder", holder}};
}

json MoveJson(const MoveStats& m) {
  return {{"proposed", m.proposed},
          {"accepted", m.accepted},
          {"rate", m.proposed ? static_cast<double>(m.accepted) / m.proposed : 0.0}};
}

std::string PlayerExtras(const Grammar& grammar, const SynthesisOutcome& outcome, uint32_t c) {
  const json actions = ActionsJson(grammar, outcome, c);
  const CharacterProblem& p = outcome.problem.characters[c];
  return json{{"player", p.id},
              {"team", p.team},
              {"role", p.role},
              {"colour", HexColour(PlayerColour(outcome.problem, c))},
              {"actions", actions}}
      .dump();
}

json ReportJson(const Grammar& grammar, const SynthesisOutcome& o) {
  const SamplerResult& r = o.result;
  json players = json::array();
  size_t position_index = 0;
  for (uint32_t c = 0; c < r.best.characters.size(); ++c) {
    const CharacterState& s = r.best.characters[c];
    const CharacterProblem& p = o.problem.characters[c];
    json actions = json::array();
    for (SymbolId a : s.actions) actions.push_back(grammar.symbol_name(a));
    json positions = json::array();
    for (const ActionConstraint& k : p.constraints) {
      if (k.kind != ActionConstraint::Kind::kPosition) continue;
      const double e = position_index < o.errors_before_post.position_m.size()
                           ? o.errors_before_post.position_m[position_index]
                           : 0.0;
      ++position_index;
      positions.push_back(
          {{"source", k.source}, {"target", {k.point.x, k.point.y}}, {"error_m", e}});
    }
    const PostProcessReport& post = o.post[c];
    const PlayerMeasures& m = o.measures.players[c];
    json ending = {{"can_continue", s.can_continue}, {"settle_frames", o.settles[c].frames}};
    if (!o.settles[c].reason.empty()) ending["settle_reason"] = o.settles[c].reason;
    json measures = {{"frozen_fraction", m.frozen_fraction},
                     {"foot_contact_speed_mps", m.foot_contact_speed_mps},
                     {"added_root_speed_mps", m.added_root_speed_mps}};
    if (m.coverage >= 0) measures["coverage"] = m.coverage;
    if (m.coverage_all >= 0) measures["coverage_all_frames"] = m.coverage_all;
    players.push_back(
        {{"id", p.id},
         {"team", p.team},
         {"role", p.role},
         {"colour", HexColour(PlayerColour(o.problem, c))},
         {"actions", actions},
         {"parse_tree", s.tree.nodes.empty() ? json() : ParseTreeJson(grammar, s.tree)},
         {"frames", s.total_frames},
         {"detail", json::parse(PlayerExtras(grammar, o, c))["actions"]},
         {"position_constraints", positions},
         {"post_processing",
          {{"max_target_error_before_m", post.max_target_error_before_m},
           {"max_target_error_after_m", post.max_target_error_after_m},
           {"foot_sliding_cm_per_contact_frame_before", post.sliding_before_cm},
           {"foot_sliding_cm_per_contact_frame_after", post.sliding_after_cm},
           {"contact_frames", post.contact_frames},
           {"max_added_root_speed_mps", post.max_added_speed_mps}}},
         {"ending", ending},
         {"measures", measures}});
  }
  json chains = json::array();
  for (const ChainStats& c : r.chains) {
    chains.push_back({{"temperature", c.temperature},
                      {"clip_substitution", MoveJson(c.clip)},
                      {"subtree_replacement", MoveJson(c.subtree)},
                      {"production_change", MoveJson(c.production)},
                      {"swap_with_next", MoveJson(c.swap)}});
  }
  const ConstraintErrors& e = o.errors_before_post;
  const SceneMeasures& m = o.measures;
  json measures = {{"max_frozen_fraction", m.max_frozen_fraction},
                   {"max_penetration_m", m.max_penetration_m},
                   {"penetration_at", m.penetration_where},
                   {"max_hand_ball_m", m.max_hand_ball_m},
                   {"max_ball_penetration_m", m.max_ball_penetration_m},
                   {"max_added_root_speed_mps", m.max_added_root_speed_mps},
                   {"foot_contact_speed_mps", m.foot_contact_speed_mps}};
  if (m.min_coverage >= 0) measures["min_coverage"] = m.min_coverage;
  if (m.min_coverage_all >= 0) measures["min_coverage_all_frames"] = m.min_coverage_all;
  return {{"diagram", o.problem.name},
          {"frame_time", o.library.frame_time},
          {"scene_frames", o.scene_frames},
          {"iterations", r.iterations},
          {"restarts", r.restarts},
          {"cancelled", r.cancelled},
          {"weights", SynthesisWeightsJson(o.weights)},
          {"terms", {{"start", TermsJson(r.initial)}, {"end", TermsJson(r.final_terms)}}},
          {"constraint_errors",
           {{"position_m", e.position_m},
            {"synch_frames", e.synch_frames},
            {"collision_frames", e.collision_frames},
            {"max_penetration_m", e.max_penetration_m},
            {"tail_frames", e.tail_frames},
            {"missing_role_symbols", e.missing_role_symbols}}},
          {"measures", measures},
          {"chains", chains},
          {"times_s",
           {{"library", o.seconds_library},
            {"index", o.seconds_index},
            {"tracks", o.seconds_tracks},
            {"bootstrap", r.bootstrap_seconds},
            {"outer_loop", r.outer_seconds},
            {"inner_loop", r.inner_seconds},
            {"coordination", r.coordinate_seconds},
            {"restarts", r.restart_seconds},
            {"plausibility_checks", r.check_seconds},
            {"barrier_wait", r.wait_seconds},
            {"chain_threads", r.thread_seconds},
            {"final_scoring", r.final_seconds},
            {"sampler_total", r.total_seconds},
            {"plausible_at", r.plausible_seconds},
            {"post_processing", o.seconds_post},
            {"ball_and_measures", o.seconds_ball}}},
          {"players", players},
          {"ball", BallJson(o.ball, o.problem.characters)},
          {"library",
           {{"clips", o.library.clips.size()},
            {"excluded", o.library.excluded.size()},
            {"notes", o.library.notes}}},
          {"notes", o.notes}};
}

CourtPlot Plot(const Grammar& grammar, const SynthesisOutcome& o) {
  CourtPlot plot;
  plot.title = o.problem.name;
  plot.rim = o.problem.rim;
  for (uint32_t c = 0; c < o.motions.size(); ++c) {
    CourtPlayerPath path;
    path.id = o.problem.characters[c].id;
    path.team = o.problem.characters[c].team;
    const CharacterState& s = o.result.best.characters[c];
    for (uint32_t f = 0; f < o.motions[c].frame_count(); ++f) {
      const glm::vec3 root = LocalTranslation(o.library.character, 0, o.motions[c].frame(f));
      path.path.emplace_back(root.x, root.z);
    }
    for (size_t a = 0; a < s.actions.size(); ++a)
      path.labels.emplace_back(s.start_frame[a], grammar.symbol_name(s.actions[a]));
    plot.players.push_back(std::move(path));
  }
  plot.diagram = o.diagram_marks;
  for (const BallFlight& f : o.ball.flights) {
    plot.arcs.push_back(CourtArc{{f.start.x, f.start.z}, {f.end.x, f.end.z}, f.to == "rim"});
  }
  return plot;
}

}  // namespace

std::vector<CourtMark> DiagramMarks(const Diagram& diagram) {
  std::vector<CourtMark> marks;
  auto mark = [](CourtMark::Kind kind, const std::string& player, std::vector<glm::vec2> points) {
    CourtMark m;
    m.kind = kind;
    m.player = player;
    m.points = std::move(points);
    return m;
  };
  std::map<std::string, glm::vec2> at;
  for (const DiagramPlayer& p : diagram.players) {
    marks.push_back(mark(CourtMark::Kind::kCircle, p.id, {p.start}));
    at[p.id] = p.start;
  }
  for (const DiagramElement& e : diagram.elements) {
    const glm::vec2 here = at[e.player];
    std::vector<glm::vec2> path{here};
    path.insert(path.end(), e.path.begin(), e.path.end());
    switch (e.type) {
      case ElementType::kMove:
        marks.push_back(mark(CourtMark::Kind::kPath, e.player, path));
        break;
      case ElementType::kScreen:
        marks.push_back(mark(CourtMark::Kind::kScreen, e.player, path));
        break;
      case ElementType::kFeint:
        marks.push_back(mark(CourtMark::Kind::kFeint, e.player, path));
        break;
      case ElementType::kPass:
        marks.push_back(mark(CourtMark::Kind::kPass, e.player, {here, at[e.receiver]}));
        break;
      case ElementType::kShoot:
        marks.push_back(mark(CourtMark::Kind::kShoot, e.player, {here, diagram.rim}));
        break;
    }
    if (!e.path.empty()) at[e.player] = e.path.back();
  }
  return marks;
}

std::vector<std::string> SynthesisFileNames(const SynthesisOutcome& o) {
  std::vector<std::string> names;
  for (uint32_t c = 0; c < o.motions.size(); ++c)
    names.push_back(o.problem.characters[c].id + ".bvh");
  for (const char* name : {"scene.glb", "report.json", "court.svg", "state.json"})
    names.push_back(name);
  return names;
}

Result<std::string> SynthesisFileBytes(const std::string& name, const Grammar& grammar,
                                       const SynthesisOutcome& o) {
  for (uint32_t c = 0; c < o.motions.size(); ++c) {
    if (name == o.problem.characters[c].id + ".bvh")
      return WriteBvh(o.library.character, o.motions[c]);
  }
  if (name == "scene.glb") {
    std::vector<GltfCharacter> characters;
    for (uint32_t c = 0; c < o.motions.size(); ++c) {
      const Srgb8 jersey = PlayerColour(o.problem, c);
      characters.push_back(
          GltfCharacter{o.problem.characters[c].id, &o.library.character, &o.motions[c],
                        PlayerExtras(grammar, o, c),
                        GltfKit{LinearColour(jersey), LinearColour(ShortsColour(jersey))}});
    }
    std::vector<GltfProp> props;
    if (!o.ball.position.empty()) {
      const json extras = {{"flights", FlightsJson(o.ball.flights)},
                           {"events", BallEventsJson(o.ball.events)}};
      props.push_back(GltfProp{"ball", kBallRadius, o.ball.position, extras.dump()});
    }
    GltfSceneOptions scene;
    scene.name = o.problem.name.empty() ? "scene" : o.problem.name;
    scene.hold_shorter = false;  // every player acts until the end (RunSynthesis)
    scene.extras_json =
        json{{"generator", "mogra synth"}, {"frame_time", o.library.frame_time}}.dump();
    auto glb = WriteSceneGlb(characters, props, o.library.frame_time, scene);
    if (!glb.ok()) return glb.error();
    return std::string(glb->begin(), glb->end());
  }
  if (name == "report.json") return ReportJson(grammar, o).dump(2) + "\n";
  if (name == "court.svg") return CourtSvg(Plot(grammar, o));
  if (name == "state.json") {
    json state = json::array();
    for (uint32_t c = 0; c < o.result.best.characters.size(); ++c) {
      const CharacterState& s = o.result.best.characters[c];
      json actions = json::array(), clips = json::array(), frames = json::array(),
           mirrored = json::array();
      for (size_t a = 0; a < s.actions.size(); ++a) {
        const LibraryClip& clip = o.library.clips[s.clips[a]];
        actions.push_back(grammar.symbol_name(s.actions[a]));
        clips.push_back(clip.clip_id);
        frames.push_back(clip.frames);  // tells trimmed variants apart
        mirrored.push_back(clip.mirrored);
      }
      state.push_back({{"id", o.problem.characters[c].id},
                       {"actions", actions},
                       {"clips", clips},
                       {"frames", frames},
                       {"mirrored", mirrored}});
    }
    return json{{"players", state}}.dump(2) + "\n";
  }
  return MakeError(ErrorCode::kNotFound, "no synthesis output named '" + name + "'");
}

// The output directory is replaced as a whole, so it may hold only what synth writes there.
Status CheckSynthesisOutputDirectory(const std::string& directory) {
  std::error_code ec;
  if (!std::filesystem::is_directory(directory, ec)) return Status::Ok();
  for (const auto& entry : std::filesystem::directory_iterator(directory, ec)) {
    const std::string name = entry.path().filename().string();
    const bool ours = entry.is_regular_file(ec) &&
                      (name == "scene.glb" || name == "report.json" || name == "court.svg" ||
                       name == "state.json" || name == kContactSheetFileName ||
                       entry.path().extension() == ".bvh");
    if (!ours) {
      std::string message = "output directory '" + directory;
      message.append("' holds '")
          .append(name)
          .append(
              "', which mogra synth did not write: synth replaces the directory as a whole, so "
              "give a "
              "new directory or one an earlier synth wrote");
      return MakeError(ErrorCode::kInvalidInput, std::move(message));
    }
  }
  if (ec) return MakeError(ErrorCode::kIo, "cannot list '" + directory + "': " + ec.message());
  return Status::Ok();
}

namespace {

// Writes every output file into `directory` (the staging directory).
Status WriteSynthesisFiles(const std::string& directory, const Grammar& grammar,
                           const SynthesisOutcome& o) {
  for (const std::string& name : SynthesisFileNames(o)) {
    auto bytes = SynthesisFileBytes(name, grammar, o);
    if (!bytes.ok()) return bytes.error();
    std::string path = directory;
    path.append("/").append(name);
    if (Status s = WriteFileAtomically(path, bytes.value()); !s.ok()) return s;
  }
  return Status::Ok();
}

}  // namespace

// Written whole or not at all: into a staging directory that then replaces `directory`.
Status WriteSynthesis(const std::string& directory, const Grammar& grammar,
                      const SynthesisOutcome& o) {
  MOGRA_TRY(CheckSynthesisOutputDirectory(directory));
  const auto failed = [&directory](const Error& error) {
    return MakeError(error.code,
                     "cannot write the output directory '" + directory + "': " + error.message);
  };
  auto staged = StagedDirectory::Create(directory);
  if (!staged.ok()) return failed(staged.error());
  if (Status s = WriteSynthesisFiles(staged->path(), grammar, o); !s) return failed(s.error());
  if (Status s = staged->Publish(); !s) return failed(s.error());
  return Status::Ok();
}

Result<Scene> ReadSynthesisState(const std::string& directory, const Grammar& grammar,
                                 const ClipLibrary& library, const SynthesisProblem& problem,
                                 std::vector<uint32_t>& restored) {
  const std::string path = directory + "/state.json";
  auto text = ReadWholeFile(path);
  if (!text.ok()) return text.error();
  return ParseSynthesisState(text.value(), path, grammar, library, problem, restored);
}

Result<Scene> ParseSynthesisState(const std::string& text, const std::string& source,
                                  const Grammar& grammar, const ClipLibrary& library,
                                  const SynthesisProblem& problem,
                                  std::vector<uint32_t>& restored) {
  MOGRA_TRY(CheckJsonNesting(text, source));
  json state = json::parse(text, nullptr, false);
  if (state.is_discarded() || !state.is_object() || !state.contains("players") ||
      !state["players"].is_array()) {
    return MakeError(ErrorCode::kInvalidInput,
                     source + ": expected {\"players\": [...]} written by mogra synth");
  }
  Scene scene;
  scene.characters.resize(problem.characters.size());
  EarleyParser parser(grammar);
  for (const json& player : state["players"]) {
    if (!player.is_object() || !player.contains("id") || !player["id"].is_string()) continue;
    uint32_t c = 0;
    while (c < problem.characters.size() &&
           problem.characters[c].id != player["id"].get<std::string>())
      ++c;
    if (c == problem.characters.size()) continue;
    std::vector<std::string> names;
    std::vector<uint32_t> clips;
    bool ok = player.contains("actions") && player.contains("clips") &&
              player["actions"].is_array() && player["clips"].is_array() &&
              player["actions"].size() == player["clips"].size();
    for (size_t a = 0; ok && a < player["actions"].size(); ++a) {
      if (!player["actions"][a].is_string() || !player["clips"][a].is_number_integer()) {
        ok = false;
        break;
      }
      names.push_back(player["actions"][a].get<std::string>());
      const int64_t id = player["clips"][a].get<int64_t>();
      // The clip's length picks a trimmed variant; without it (older files), the full clip.
      const json* frames = player.contains("frames") && player["frames"].is_array() &&
                                   a < player["frames"].size() &&
                                   player["frames"][a].is_number_unsigned()
                               ? &player["frames"][a]
                               : nullptr;
      const bool mirrored = player.contains("mirrored") && player["mirrored"].is_array() &&
                            a < player["mirrored"].size() && player["mirrored"][a].is_boolean() &&
                            player["mirrored"][a].get<bool>();
      uint32_t found = UINT32_MAX;
      for (uint32_t k = 0; k < library.clips.size() && found == UINT32_MAX; ++k) {
        const LibraryClip& clip = library.clips[k];
        if (clip.clip_id != id || clip.symbol_name != names.back() || clip.mirrored != mirrored)
          continue;
        const bool wanted = frames ? clip.frames == frames->get<uint32_t>() : clip.trimmed_from < 0;
        if (wanted) found = k;
      }
      ok = found != UINT32_MAX;
      clips.push_back(found);
    }
    if (!ok) continue;
    const std::vector<SymbolId> ids = ActionIds(grammar, names);
    ParseResult parsed =
        ParseWithTree(parser, ids, grammar.find_symbol(problem.characters[c].start_symbol));
    if (!parsed.valid) continue;
    scene.characters[c].tree = std::move(parsed.tree);
    scene.characters[c].actions = ids;
    scene.characters[c].clips = std::move(clips);
    restored.push_back(c);
  }
  return scene;
}

}  // namespace mogra
