// synth --grammar FILE DIAGRAM -o OUTDIR: a tactics-board diagram to multi-character animation.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/context.h"
#include "cli/output.h"
#include "grammars/mg_reader.h"
#include "synth/contact_sheet.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"
#include "synth/weights_json.h"

namespace mogra::cli {
namespace {

struct SynthArgs {
  std::string grammar = DefaultGrammarPath(), diagram, output, from, weights,
              character_take = kDefaultCharacterTake;
  uint64_t seed = 1;
  uint32_t chains = 2, iterations = 20000, inner = 40,
           restart_after = SamplerOptions{}.restart_after;
  double time_limit = 10.0;
  bool no_foot_lock = false, until_plausible = false, preview = false;
  std::vector<uint32_t> preview_frames;
  std::vector<int> preview_size;
};

using Clock = std::chrono::steady_clock;
double Seconds(Clock::time_point since) {
  return std::chrono::duration<double>(Clock::now() - since).count();
}

int RunSynth(const Context& context, const SynthArgs& args) {
  const auto wall_start = Clock::now();
  auto grammar = LoadGrammar(args.grammar);
  if (!grammar.ok()) {
    std::fprintf(stderr, "mogra: error: %s\n", grammar.error().message.c_str());
    return kExitUsage;
  }
  auto diagram = ReadDiagram(args.diagram);
  if (!diagram.ok()) {
    std::fprintf(stderr, "mogra: error: %s\n", diagram.error().message.c_str());
    return kExitUsage;
  }
  auto problem = CompileDiagram(diagram.value(), grammar.value());
  if (!problem.ok()) {
    std::printf("%s: infeasible: %s\n", args.diagram.c_str(), problem.error().message.c_str());
    return kExitFailure;
  }
  SynthesisRunOptions options;
  if (!args.weights.empty()) {
    if (Status s = ReadSynthesisWeights(args.weights, options.weights); !s) {
      std::fprintf(stderr, "mogra: error: %s\n", s.error().message.c_str());
      return kExitUsage;
    }
  }
  if (Status s = CheckSynthesisOutputDirectory(args.output); !s) {
    std::fprintf(stderr, "mogra: error: %s\n", s.error().message.c_str());
    return kExitUsage;
  }
  auto library = context.OpenLibrary();
  if (!library) return ReportError(library.error());
  const double setup_seconds = Seconds(wall_start);
  options.sampler.seed = args.seed;
  options.sampler.chains = args.chains;
  options.sampler.outer_iterations = args.iterations;
  options.sampler.restart_after = args.restart_after;
  options.sampler.inner_iterations = args.inner;
  options.sampler.time_limit_s = args.time_limit;
  if (args.until_plausible) {
    options.sampler.StopWhenPlausible();
  }
  options.library.character_take = args.character_take;
  options.from_directory = args.from;
  options.lock_feet = !args.no_foot_lock;
  const bool tty = isatty(STDERR_FILENO) != 0;
  options.sampler.progress = [tty, chains = args.chains](const SamplerProgress& p) {
    if (tty && (p.iteration % 10 == 0)) {
      std::fprintf(stderr, "\r%u chain(s)  iteration %u  best -log P %.3f   ", chains, p.iteration,
                   p.best_energy);
    }
  };
  auto outcome = RunSynthesis(library.value(), grammar.value(), problem.value(), options);
  if (tty) std::fprintf(stderr, "\n");
  if (!outcome.ok()) return ReportError(outcome.error());
  outcome->diagram_marks = DiagramMarks(diagram.value());
  auto t0 = Clock::now();
  if (Status s = WriteSynthesis(args.output, grammar.value(), outcome.value()); !s.ok())
    return ReportError(s.error());
  const double write_seconds = Seconds(t0);
  t0 = Clock::now();
  const std::string preview = args.output + "/" + kContactSheetFileName;
  if (args.preview) {
    ContactSheetOptions sheet;
    sheet.subtitle = args.diagram + ", seed " + std::to_string(args.seed) + ", " +
                     std::to_string(args.chains) + " chain(s)";
    sheet.frames = args.preview_frames;
    if (args.preview_size.size() == 2) {
      sheet.panel_width = args.preview_size[0];
      sheet.panel_height = args.preview_size[1];
    }
    if (Status s = WriteContactSheet(preview, outcome.value(), sheet); !s.ok())
      return ReportError(s.error());
  }
  const double preview_seconds = Seconds(t0);

  const SamplerResult& r = outcome->result;
  const ConstraintErrors& e = outcome->errors_before_post;
  const SynthesisOutcome& o = outcome.value();
  std::printf(
      "synthesised %s: %zu player(s), %u frames (%.2f s), %u iteration(s) on %u chain(s), "
      "%u restart(s)\n",
      problem->name.c_str(), problem->characters.size(), o.scene_frames,
      o.scene_frames * o.library.frame_time, r.iterations, args.chains, r.restarts);
  // Every phase of the wall time, so that they add up (the rest is process start and exit).
  const double wall = Seconds(wall_start);
  const double accounted = setup_seconds + o.seconds_library + o.seconds_index + o.seconds_tracks +
                           r.total_seconds + o.seconds_post + o.seconds_ball + write_seconds +
                           preview_seconds;
  std::printf(
      "time %.2f s: setup %.2f, library %.2f, index %.2f, tracks %.2f, sampler %.2f (bootstrap "
      "%.2f, outer %.2f, inner %.2f, coordination %.2f [restarts %.2f, checks %.2f], barrier "
      "wait %.2f, final %.2f), post-processing %.2f, ball and measures %.2f, writing %.2f, "
      "preview %.2f; unaccounted %.2f\n",
      wall, setup_seconds, o.seconds_library, o.seconds_index, o.seconds_tracks, r.total_seconds,
      r.bootstrap_seconds, r.outer_seconds, r.inner_seconds, r.coordinate_seconds,
      r.restart_seconds, r.check_seconds, r.wait_seconds, r.final_seconds, o.seconds_post,
      o.seconds_ball, write_seconds, preview_seconds, wall - accounted);
  std::printf("-log P: %.3f at the start, %.3f at the end\n", r.initial.total(),
              r.final_terms.total());
  for (uint32_t c = 0; c < r.best.characters.size(); ++c) {
    std::string actions;
    for (SymbolId a : r.best.characters[c].actions)
      actions += (actions.empty() ? "" : " ") + grammar->symbol_name(a);
    const PostProcessReport& post = outcome->post[c];
    const PlayerMeasures& m = o.measures.players[c];
    std::printf(
        "  %-4s %-8s X = %s\n       %u frames%s; root targets off by %.2f m before "
        "post-processing, %.3f m after (adding at most %.2f m/s); foot sliding %.2f -> %.2f cm "
        "per contact frame; frozen %.0f%%",
        problem->characters[c].id.c_str(), problem->characters[c].team.c_str(), actions.c_str(),
        r.best.characters[c].total_frames,
        o.settles[c].frames ? (" + " + std::to_string(o.settles[c].frames) + " settling (" +
                               o.settles[c].reason + ")")
                                  .c_str()
                            : "",
        post.max_target_error_before_m, post.max_target_error_after_m, post.max_added_speed_mps,
        post.sliding_before_cm, post.sliding_after_cm, 100.0 * m.frozen_fraction);
    if (m.coverage >= 0 && m.coverage_all >= 0 && m.coverage != m.coverage_all) {
      std::printf(
          "; covers its mark %.0f%% of the time it has no other instruction (%.0f%% of all)",
          100.0 * m.coverage, 100.0 * m.coverage_all);
    } else if (m.coverage_all >= 0) {
      std::printf("; covers its mark %.0f%% of the time", 100.0 * m.coverage_all);
    }
    std::printf("\n");
  }
  double worst_position = 0, worst_synch = 0;
  for (double d : e.position_m) worst_position = std::max(worst_position, d);
  for (double d : e.synch_frames) worst_synch = std::max(worst_synch, d);
  std::printf(
      "constraints (sampler output): worst position %.2f m, worst synch %.1f frames, bodies "
      "overlap by %.1f cm at most, %u role symbol(s) missing\n",
      worst_position, worst_synch, 100.0 * e.max_penetration_m, e.missing_role_symbols);
  std::printf(
      "scene: deepest body overlap %.1f cm%s; ball %.0f cm from the hand at most at releases and "
      "catches, %u flight(s), %zu event(s), overlapping a body by %.1f cm at most%s\n",
      100.0 * o.measures.max_penetration_m,
      o.measures.max_penetration_m > 0 ? (" (" + o.measures.penetration_where + ")").c_str() : "",
      100.0 * o.ball.max_hand_distance_m, static_cast<unsigned>(o.ball.flights.size()),
      o.ball.events.size(), 100.0 * o.ball.max_body_penetration_m,
      o.ball.max_body_penetration_m > 0 ? (" (" + o.ball.penetration_where + ")").c_str() : "");
  if (r.plausible_seconds >= 0) {
    std::printf(
        "plausible (positions <= 0.3 m, synchs <= 2 frames, every player acting to the end, bodies "
        "overlapping <= 2 cm) after %.2f s\n",
        r.plausible_seconds);
  }
  for (const std::string& note : outcome->notes) std::printf("note: %s\n", note.c_str());
  // "screen/" and "screen" name the same folder: print its files as one path each.
  const std::string folder = std::filesystem::path(args.output).lexically_normal().string();
  const std::string in = folder.empty() || folder.back() == '/' ? folder : folder + "/";
  std::printf("wrote %s: scene.glb, %zu BVH file(s), report.json, court.svg, state.json%s\n",
              in.c_str(), problem->characters.size(), args.preview ? ", contact_sheet.png" : "");
  return kExitOk;
}

}  // namespace

void RegisterSynthCommand(CLI::App& app, Context& context) {
  auto args = std::make_shared<SynthArgs>();
  auto* synth = app.add_subcommand(
      "synth",
      "Synthesise a multi-character scene from a tactics-board diagram (multi-level MCMC)");
  synth->add_option("diagram", args->diagram, "Diagram file (JSON, docs/diagram-format.md)")
      ->required();
  synth->add_option("--grammar", args->grammar, "Grammar file (.mg; " + DefaultGrammarHelp() + ")");
  synth->add_option("-o,--output", args->output, "Output directory")->required();
  synth->add_option("--seed", args->seed,
                    "Random seed (the result is deterministic for a seed and chain count)");
  synth->add_option("--chains", args->chains, "Parallel-tempering chains, one thread each")
      ->check(CLI::Range(1u, 64u));
  synth->add_option("--iterations", args->iterations, "Outer-loop iterations (structure moves)");
  synth->add_option("--inner", args->inner,
                    "Inner-loop iterations (clip moves) per outer iteration");
  synth->add_option("--restart-after", args->restart_after,
                    "Restart from a fresh bootstrap after this many outer iterations without "
                    "progress (0: never)");
  synth->add_option("--time-limit", args->time_limit, "Stop after this many seconds (0: no limit)");
  synth->add_option("--from", args->from,
                    "Restart from an earlier output directory (incremental update)");
  synth->add_option("--character-take", args->character_take,
                    "Take whose skeleton every player uses");
  synth->add_option("--weights", args->weights,
                    "JSON file overriding any of the plausibility weights (docs/synthesis.md)");
  synth->add_flag("--until-plausible", args->until_plausible,
                  "Stop as soon as the scene is plausible");
  synth->add_flag("--no-foot-lock", args->no_foot_lock, "Skip foot locking in post-processing");
  synth->add_flag("--preview", args->preview,
                  "Also write OUTDIR/contact_sheet.png: a few moments of the scene from half court "
                  "and from the sideline");
  synth
      ->add_option("--preview-frames", args->preview_frames,
                   "The moments of the contact sheet (scene frames; default: six evenly spaced)")
      ->delimiter(',');
  synth
      ->add_option(
          "--preview-size", args->preview_size,
          "Width and height of each picture of the contact sheet, pixels (default 480,360)")
      ->delimiter(',')
      ->expected(2)
      ->check(CLI::Range(64, 4096));
  synth->callback(
      [&context, args] { context.run = [&context, args] { return RunSynth(context, *args); }; });
}

}  // namespace mogra::cli
