// The downloads of a finished board run. Every synthesis file is SynthesisFileBytes of the run's
// outcome, so it is byte for byte what `mogra synth` writes for that diagram, seed and state
// (report.json differs only in its timings and in the note naming the state restarted from).
//
//   scene.glb  court.svg  report.json  state.json  <id>.bvh   as `mogra synth -o DIR` writes them
//   bvh.zip    every <id>.bvh in one ZIP archive
//   diagram.json  the diagram as submitted
#pragma once

#include <string>
#include <vector>

#include "board/board_service.h"

namespace mogra {

struct BoardFile {
  std::string name;
  std::string mime;
  std::string bytes;
};

std::vector<std::string> BoardFileNames(const BoardResult& result);
// kNotFound for a name BoardFileNames does not list.
Result<BoardFile> BoardFileOf(const BoardResult& result, const Grammar& grammar,
                              const std::string& name);

}  // namespace mogra
