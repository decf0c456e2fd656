// synth --grammar FILE DIAGRAM -o OUTDIR: a tactics-board diagram to multi-character animation.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "cli/context.h"
#include "cli/output.h"
#include "grammars/mg_reader.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"
#include "synth/weights_json.h"

namespace mogra::cli {
namespace {

struct SynthArgs {
  std::string grammar = DefaultGrammarPath(), diagram, output, from, weights,
              character_take = "06_14";
  uint64_t seed = 1;
  uint32_t chains = 2, iterations = 20000, inner = 40,
           restart_after = SamplerOptions{}.restart_after;
  double time_limit = 10.0;
  bool no_foot_lock = false, until_plausible = false;
};

int RunSynth(const Context& context, const SynthArgs& args) {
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
  options.sampler.seed = args.seed;
  options.sampler.chains = args.chains;
  options.sampler.outer_iterations = args.iterations;
  options.sampler.restart_after = args.restart_after;
  options.sampler.inner_iterations = args.inner;
  options.sampler.time_limit_s = args.time_limit;
  if (args.until_plausible) {
    options.sampler.plausible_position_m = 0.3;
    options.sampler.plausible_synch_frames = 2.0;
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
  if (Status s = WriteSynthesis(args.output, grammar.value(), outcome.value()); !s.ok())
    return ReportError(s.error());

  const SamplerResult& r = outcome->result;
  const ConstraintErrors& e = outcome->errors_before_post;
  std::printf(
      "synthesised %s: %zu player(s), %u iteration(s) on %u chain(s), %u restart(s), in %.2f s "
      "(bootstrap %.2f s, outer %.2f s, inner %.2f s)\n",
      problem->name.c_str(), problem->characters.size(), r.iterations, args.chains, r.restarts,
      r.total_seconds, r.bootstrap_seconds, r.outer_seconds, r.inner_seconds);
  std::printf("-log P: %.3f at the start, %.3f at the end\n", r.initial.total(),
              r.final_terms.total());
  for (uint32_t c = 0; c < r.best.characters.size(); ++c) {
    std::string actions;
    for (SymbolId a : r.best.characters[c].actions)
      actions += (actions.empty() ? "" : " ") + grammar->symbol_name(a);
    const PostProcessReport& post = outcome->post[c];
    std::printf(
        "  %-4s %-8s X = %s\n       %u frames; root targets off by %.2f m before post-processing, "
        "%.3f m after; foot sliding %.2f -> %.2f cm per contact frame\n",
        problem->characters[c].id.c_str(), problem->characters[c].team.c_str(), actions.c_str(),
        r.best.characters[c].total_frames, post.max_target_error_before_m,
        post.max_target_error_after_m, post.sliding_before_cm, post.sliding_after_cm);
  }
  double worst_position = 0, worst_synch = 0;
  for (double d : e.position_m) worst_position = std::max(worst_position, d);
  for (double d : e.synch_frames) worst_synch = std::max(worst_synch, d);
  std::printf(
      "constraints (sampler output): worst position %.2f m, worst synch %.1f frames, %u colliding "
      "frame(s), %u role symbol(s) missing\n",
      worst_position, worst_synch, e.collision_frames, e.missing_role_symbols);
  if (r.plausible_seconds >= 0)
    std::printf("plausible (positions <= 0.3 m, synchs <= 2 frames, no collision) after %.2f s\n",
                r.plausible_seconds);
  for (const std::string& note : outcome->notes) std::printf("note: %s\n", note.c_str());
  // "screen/" and "screen" name the same folder: print its files as one path each.
  const std::string folder = std::filesystem::path(args.output).lexically_normal().string();
  const std::string in = folder.empty() || folder.back() == '/' ? folder : folder + "/";
  std::printf("wrote %s: scene.glb, %zu BVH file(s), report.json, court.svg, state.json\n", in.c_str(),
              problem->characters.size());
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
  synth->add_option("--grammar", args->grammar, "Grammar file (default grammars/basketball.mg)");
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
  synth->callback(
      [&context, args] { context.run = [&context, args] { return RunSynth(context, *args); }; });
}

}  // namespace mogra::cli
