// court.svg on the shipped diagrams (issue 22 item 16): every one of examples/diagrams/*.json is
// synthesised from the curated basketball library (scripts/build-library.sh over the sample
// corpus) and its court.svg is read back: no two label boxes intersect.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "grammars/mg_reader.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"
#include "tests/support/test_support.h"
#include "tests/synth/court_svg_label_boxes.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
const std::string kSource = MOGRA_SOURCE_DIR;

TEST(CourtSvgDiagrams, NoTwoLabelsOverlapOnAnyShippedDiagram) {
  if (test::SampleBvhFiles().empty()) GTEST_SKIP() << "no sample corpus";
  test::TempDir dir;
  const std::string db = (dir.path() / "basketball.mogra").string();
  const std::string build = "MOGRA='" + test::MograBinary() + "' MOGRA_SAMPLES='" +
                            test::SamplesDir().string() + "' bash '" + kSource +
                            "/scripts/build-library.sh' '" + db + "' > '" +
                            (dir.path() / "build.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(build.c_str()), 0)
      << "scripts/build-library.sh failed; see " << dir.path() / "build.log";
  auto grammar = LoadGrammar(kSource + "/grammars/basketball.mg");
  ASSERT_TRUE(grammar.ok()) << grammar.error().message;
  auto library = Library::Open(db);
  ASSERT_TRUE(library.ok()) << library.error().message;
  size_t diagrams = 0;
  std::vector<fs::path> files;
  for (const auto& entry : fs::directory_iterator(kSource + "/examples/diagrams")) {
    if (entry.path().extension() == ".json") files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    auto diagram = ReadDiagram(file.string());
    ASSERT_TRUE(diagram.ok()) << diagram.error().message;
    auto problem = CompileDiagram(diagram.value(), *grammar);
    ASSERT_TRUE(problem.ok()) << problem.error().message;
    SynthesisRunOptions options;
    options.sampler.seed = 1;
    options.sampler.chains = 2;
    options.sampler.outer_iterations = 1000;  // fixed work, no time limit: deterministic
    options.sampler.time_limit_s = 0;
    options.library.character_take = "06_14";
    auto outcome = RunSynthesis(library.value(), *grammar, problem.value(), options);
    ASSERT_TRUE(outcome.ok()) << outcome.error().message;
    outcome->diagram_marks = DiagramMarks(diagram.value());
    const fs::path out = dir.path() / file.stem();
    ASSERT_TRUE(WriteSynthesis(out.string(), *grammar, outcome.value()).ok());
    const std::vector<test::SvgLabelBox> boxes =
        test::SvgLabelBoxes(test::ReadTextFile(out / "court.svg"));
    EXPECT_GE(boxes.size(), problem->characters.size());  // at least every player's id
    for (size_t i = 0; i < boxes.size(); ++i) {
      for (size_t j = i + 1; j < boxes.size(); ++j) {
        EXPECT_FALSE(boxes[i].Intersects(boxes[j]))
            << "'" << boxes[i].text << "' and '" << boxes[j].text << "' overlap";
      }
    }
    ++diagrams;
  }
  EXPECT_EQ(diagrams, 7u);
}

}  // namespace
}  // namespace mogra
