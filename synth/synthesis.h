// The whole of `mogra synth`: a compiled diagram and a database in, a synthesised scene out.
//
//   LoadSynthesisResources  the clip library (clip_library.h), its tracks and the transition
//                  index (index_store.h, rebuilt when stale): what every run over one database
//                  shares (the tactics board keeps them loaded between runs);
//   RunSynthesis   runs the sampler (sampler.h) on them, splices and post-processes every player
//                  (scene_motion.h) to the scene's end (settling those who stop early), computes
//                  the ball's track (ball_track.h) and measures the result (scene_measures.h). A
//                  library function: the CLI, the bench and the board call it alike, with
//                  SamplerOptions::progress and ::cancel;
//   WriteSynthesis writes OUTDIR/scene.glb, one BVH per player, report.json, court.svg and
//                  state.json (what `--from` restarts from). The directory appears whole or
//                  not at all (StagedDirectory, core/file_io.h): it is written beside OUTDIR
//                  and renamed onto it, so an existing OUTDIR may hold only synth's own files.
//                  SynthesisFileBytes gives any one of its files in memory, byte for byte the same.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "core/motion.h"
#include "core/result.h"
#include "db/library.h"
#include "grammars/grammar.h"
#include "synth/ball_track.h"
#include "synth/clip_library.h"
#include "synth/clip_tracks.h"
#include "synth/court_svg.h"
#include "synth/diagram.h"
#include "synth/problem.h"
#include "synth/sampler.h"
#include "synth/scene_bodies.h"
#include "synth/scene_measures.h"
#include "synth/scene_motion.h"
#include "synth/transition_index.h"

namespace mogra {

struct SynthesisRunOptions {
  SamplerOptions sampler;
  SynthesisWeights weights;
  ClipLibraryOptions library;
  std::string from_directory;  // an earlier OUTDIR: restart from its state.json
  // Or the text of such a state.json (SynthesisFileBytes("state.json", …) of an earlier run):
  // the same restart without a file. Used when from_directory is empty.
  std::string from_state;
  bool lock_feet = true;
};

// What every run over one database shares. Immutable once loaded; several runs may read one
// concurrently.
struct SynthesisResources {
  ClipLibrary library;
  ClipTracks tracks;
  TransitionIndex index;
  int64_t catalog_revision = -1;  // Library::CatalogRevision when loaded (reload when it moves)
  double seconds_library = 0, seconds_index = 0, seconds_tracks = 0;
};

Result<SynthesisResources> LoadSynthesisResources(Library& library, const Grammar& grammar,
                                                  const ClipLibraryOptions& options);

// How a player's motion ends: frames of the settle clip after its last action, and why.
struct PlayerSettle {
  uint32_t frames = 0;
  std::string reason;  // "" without a settle
};

struct SynthesisOutcome {
  SynthesisProblem problem;
  SynthesisWeights weights;  // what −log P was computed with
  ClipLibrary library;
  SamplerResult result;
  uint32_t scene_frames = 0;    // every motion's length: SceneEvaluator::SceneEnd
  std::vector<Motion> motions;  // per player, post-processed, scene_frames each
  std::vector<PostProcessReport> post;
  std::vector<PlayerSettle> settles;
  ConstraintErrors errors_before_post;
  SceneBodies bodies;  // the motions' bodies, per frame
  BallTrack ball;
  SceneMeasures measures;
  std::vector<std::string> notes;        // library exclusions, restarts, …
  std::vector<CourtMark> diagram_marks;  // the diagram as drawn, for court.svg (DiagramMarks)
  std::vector<uint32_t> restored;        // players restarted from the earlier state (--from)
  // Wall time of the phases outside the sampler (whose own are in result): loading the library,
  // the index, the clips' tracks (the resources'; tracks also counts, with --from, reading the
  // earlier scene); splicing and post-processing; the bodies, the ball and the measures.
  double seconds_library = 0, seconds_index = 0, seconds_tracks = 0, seconds_post = 0,
         seconds_ball = 0;
};

// LoadSynthesisResources, then RunSynthesis on them (`mogra synth`).
Result<SynthesisOutcome> RunSynthesis(Library& library, const Grammar& grammar,
                                      const SynthesisProblem& problem,
                                      const SynthesisRunOptions& options);
// A run on resources already loaded (options.library is not used: it was applied at loading).
// The outcome's seconds_library, seconds_index and seconds_tracks are the resources'.
Result<SynthesisOutcome> RunSynthesis(const SynthesisResources& resources, const Grammar& grammar,
                                      const SynthesisProblem& problem,
                                      const SynthesisRunOptions& options);

// The diagram's own marks (circles, paths, passes, shots, screens, feints) for court.svg.
std::vector<CourtMark> DiagramMarks(const Diagram& diagram);

Status WriteSynthesis(const std::string& directory, const Grammar& grammar,
                      const SynthesisOutcome& outcome);
// What WriteSynthesis refuses up front: an existing `directory` with files synth did not write.
Status CheckSynthesisOutputDirectory(const std::string& directory);

// The files WriteSynthesis writes, in its order: one <id>.bvh per player, scene.glb,
// report.json, court.svg, state.json.
std::vector<std::string> SynthesisFileNames(const SynthesisOutcome& outcome);
// One of them, byte for byte as WriteSynthesis writes it; kNotFound for any other name.
Result<std::string> SynthesisFileBytes(const std::string& name, const Grammar& grammar,
                                       const SynthesisOutcome& outcome);

// state.json of an earlier run → a scene for `problem` (players matched by id; players not in the
// state, or whose clips are gone, are left out of the returned list of indices).
Result<Scene> ReadSynthesisState(const std::string& directory, const Grammar& grammar,
                                 const ClipLibrary& library, const SynthesisProblem& problem,
                                 std::vector<uint32_t>& restored);
// The same from the file's text; `source` names it in messages.
Result<Scene> ParseSynthesisState(const std::string& text, const std::string& source,
                                  const Grammar& grammar, const ClipLibrary& library,
                                  const SynthesisProblem& problem, std::vector<uint32_t>& restored);

}  // namespace mogra
