// The whole of `mogra synth`: a compiled diagram and a database in, a synthesised scene out.
//
//   RunSynthesis   loads the clip library (clip_library.h) and the transition index
//                  (index_store.h, rebuilt when stale), runs the sampler (sampler.h), splices and
//                  post-processes every player (scene_motion.h) and computes the ball's track;
//   WriteSynthesis writes OUTDIR/scene.glb, one BVH per player, report.json, court.svg and
//                  state.json (what `--from` restarts from). The directory appears whole or
//                  not at all (StagedDirectory, core/file_io.h): it is written beside OUTDIR
//                  and renamed onto it, so an existing OUTDIR may hold only synth's own files.
#pragma once

#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/motion.h"
#include "core/result.h"
#include "db/library.h"
#include "grammars/grammar.h"
#include "synth/clip_library.h"
#include "synth/court_svg.h"
#include "synth/diagram.h"
#include "synth/problem.h"
#include "synth/sampler.h"
#include "synth/scene_motion.h"

namespace mogra {

struct SynthesisRunOptions {
  SamplerOptions sampler;
  SynthesisWeights weights;
  ClipLibraryOptions library;
  std::string from_directory;  // an earlier OUTDIR: restart from its state.json
  bool lock_feet = true;
};

struct BallFlight {
  uint32_t release_frame = 0, catch_frame = 0;
  std::string from, to;  // player ids; `to` is "rim" for a shot
  glm::vec3 start{0.0f}, end{0.0f};
};

struct SynthesisOutcome {
  SynthesisProblem problem;
  SynthesisWeights weights;  // what −log P was computed with
  ClipLibrary library;
  SamplerResult result;
  std::vector<Motion> motions;  // per player, post-processed
  std::vector<PostProcessReport> post;
  ConstraintErrors errors_before_post;
  std::vector<glm::vec3> ball;  // per scene frame
  std::vector<BallFlight> flights;
  std::vector<std::string> notes;        // library exclusions, restarts, …
  std::vector<CourtMark> diagram_marks;  // the diagram as drawn, for court.svg (DiagramMarks)
  double seconds_library = 0, seconds_index = 0, seconds_post = 0;
};

Result<SynthesisOutcome> RunSynthesis(Library& library, const Grammar& grammar,
                                      const SynthesisProblem& problem,
                                      const SynthesisRunOptions& options);

// The diagram's own marks (circles, paths, passes, shots, screens, feints) for court.svg.
std::vector<CourtMark> DiagramMarks(const Diagram& diagram);

Status WriteSynthesis(const std::string& directory, const Grammar& grammar,
                      const SynthesisOutcome& outcome);
// What WriteSynthesis refuses up front: an existing `directory` with files synth did not write.
Status CheckSynthesisOutputDirectory(const std::string& directory);

// state.json of an earlier run → a scene for `problem` (players matched by id; players not in the
// state, or whose clips are gone, are left out of the returned list of indices).
Result<Scene> ReadSynthesisState(const std::string& directory, const Grammar& grammar,
                                 const ClipLibrary& library, const SynthesisProblem& problem,
                                 std::vector<uint32_t>& restored);

}  // namespace mogra
