#include "board/board_json.h"

#include <algorithm>
#include <cmath>

#include "board/board_files.h"
#include "synth/actions_json.h"
#include "synth/court_svg.h"
#include "synth/player_colours.h"

namespace mogra {

using json = nlohmann::json;

json DiagramCheckJson(const DiagramCheck& check) {
  json out = {{"readable", check.readable},
              {"feasible", check.feasible},
              {"reason", check.feasible ? json() : json(check.reason)}};
  out["message"] = check.feasible   ? json("feasible")
                   : check.readable ? json("infeasible: " + check.reason)
                                    : json(check.reason);
  out["fault"] =
      check.feasible || !check.readable
          ? json()
          : json{{"element", check.fault.element < 0 ? json() : json(check.fault.element)},
                 {"players", check.fault.players}};
  json players = json::array();
  std::string holder;
  for (uint32_t i = 0; i < check.problem.characters.size(); ++i) {
    const CharacterProblem& c = check.problem.characters[i];
    // The kit scene.glb, court.svg and the contact sheet give this player (player_colours.h).
    players.push_back({{"id", c.id},
                       {"team", c.team},
                       {"role", c.role},
                       {"has_ball", c.has_ball},
                       {"colour", HexColour(PlayerColour(check.problem, i))}});
    if (c.has_ball) holder = c.id;
  }
  out["players"] = players;
  out["ball_holder"] = holder.empty() ? json() : json(holder);
  return out;
}

json LibraryStatusJson(const BoardLibraryStatus& s) {
  const char* state = s.state == BoardLibraryStatus::State::kReady      ? "ready"
                      : s.state == BoardLibraryStatus::State::kUnusable ? "unusable"
                                                                        : "loading";
  return {{"state", state},           {"message", s.message},
          {"clips", s.clips},         {"terminals_missing", s.terminals_missing},
          {"character", s.character}, {"catalog_revision", s.catalog_revision}};
}

json ResultJson(const BoardResult& r, const Grammar& grammar, const BoardOptions& options) {
  const SynthesisOutcome& o = r.outcome;
  const SamplerResult& s = o.result;
  const ClipLibrary& library = o.library;
  json players = json::array();
  uint32_t frames = 0;
  for (uint32_t c = 0; c < s.best.characters.size(); ++c) {
    const CharacterProblem& p = o.problem.characters[c];
    const json actions = ActionsJson(grammar, o, c);
    const bool restored = std::find(o.restored.begin(), o.restored.end(), c) != o.restored.end();
    if (c < o.motions.size()) frames = std::max(frames, o.motions[c].frame_count());
    players.push_back({{"id", p.id},
                       {"team", p.team},
                       {"role", p.role},
                       {"restored", restored},
                       {"actions", actions}});
  }
  const ConstraintErrors& e = o.errors_before_post;
  std::string command = "mogra --db " + options.db_path + " synth diagram.json -o out --seed " +
                        std::to_string(r.settings.seed) + " --chains " +
                        std::to_string(options.chains) + " --until-plausible";
  char limit[32];
  std::snprintf(limit, sizeof limit, "%g", options.time_limit_s);
  command += std::string(" --time-limit ") + limit;
  if (r.from_previous) command += " --from previous/";
  return {{"run", r.run},
          {"seed", r.settings.seed},
          {"chains", options.chains},
          {"from_previous", r.from_previous},
          {"cancelled", r.cancelled},
          {"plausible", r.plausible},
          {"neg_log_p", s.final_terms.total()},
          {"iterations", s.iterations},
          {"restarts", s.restarts},
          {"frames", frames},
          {"frame_time", library.frame_time},
          {"constraint_errors",
           {{"position_m", e.position_m},
            {"synch_frames", e.synch_frames},
            {"collision_frames", e.collision_frames},
            {"missing_role_symbols", e.missing_role_symbols}}},
          {"times_s",
           {{"queue", r.queue_s},
            {"sampler", r.sampler_s},
            {"plausible_at", s.plausible_seconds},
            {"post_processing", r.post_s},
            {"glb", r.glb_s},
            {"server", r.server_s}}},
          {"players", players},
          {"notes", o.notes},
          {"files", BoardFileNames(r)},
          {"command", command}};
}

json SnapshotJson(const BoardSnapshot& snapshot, const Grammar& grammar,
                  const BoardOptions& options) {
  const RunProgress& p = snapshot.progress;
  json run = {{"run", p.run},
              {"state", RunStateName(p.state)},
              {"iteration", p.iteration},
              {"restarts", p.restarts},
              {"neg_log_p", p.best_energy},
              {"plausible", p.plausible},
              {"seconds", p.seconds},
              {"from_previous", p.from_previous},
              {"error", p.error.empty() ? json() : json(p.error)}};
  return {{"board", snapshot.id},
          {"version", snapshot.version},
          {"run", run},
          {"result", snapshot.result ? ResultJson(*snapshot.result, grammar, options) : json()}};
}

namespace {
// Metres to the millimetre, so that 1.2f reads 1.2 rather than 1.2000000476837158.
double Millimetres(float metres) {
  return std::round(static_cast<double>(metres) * 1000.0) / 1000.0;
}
}  // namespace

json CourtJson() {
  const FibaHalfCourt c;
  return {{"half_width", Millimetres(c.half_width)},
          {"depth", Millimetres(c.depth)},
          {"rim_from_baseline", Millimetres(c.rim_from_baseline)},
          {"key_half_width", Millimetres(c.key_half_width)},
          {"key_depth", Millimetres(c.key_depth)},
          {"three_radius", Millimetres(c.three_radius)},
          {"three_side", Millimetres(c.three_side)},
          {"free_throw_radius", Millimetres(c.free_throw_radius)},
          {"restricted_radius", Millimetres(c.restricted_radius)},
          {"rim_radius", Millimetres(c.rim_radius)},
          {"backboard_from_baseline", Millimetres(c.backboard_from_baseline)},
          {"backboard_half_width", Millimetres(c.backboard_half_width)},
          {"centre_radius", Millimetres(c.centre_radius)}};
}

}  // namespace mogra
