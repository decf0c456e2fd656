// court.svg on the shipped diagrams (issue 22 item 16): every one of examples/diagrams/*.json is
// synthesised from the curated basketball library (scripts/build-library.sh over the sample
// corpus) and its court.svg is read back: no two label boxes intersect.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "grammars/mg_reader.h"
#include "synth/diagram.h"
#include "synth/synthesis.h"
#include "tests/support/test_support.h"

namespace mogra {
namespace {

namespace fs = std::filesystem;
const std::string kSource = MOGRA_SOURCE_DIR;

struct Box {
  std::string text;
  float x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

// The boxes court.svg gives its labels: data-box="lo.x lo.y hi.x hi.y" on <text class="label">.
std::vector<Box> LabelBoxes(const std::string& svg) {
  std::vector<Box> boxes;
  const std::string tag = "<text class=\"label\"";
  for (size_t at = svg.find(tag); at != std::string::npos; at = svg.find(tag, at + 1)) {
    Box box;
    const size_t data = svg.find("data-box=\"", at) + 10;
    std::istringstream(svg.substr(data, 80)) >> box.x0 >> box.y0 >> box.x1 >> box.y1;
    const size_t open = svg.find('>', at) + 1;
    box.text = svg.substr(open, svg.find("</text>", open) - open);
    boxes.push_back(box);
  }
  return boxes;
}

TEST(CourtSvgDiagrams, NoTwoLabelsOverlapOnAnyShippedDiagram) {
  if (test::SampleBvhFiles().empty()) GTEST_SKIP() << "no sample corpus";
  test::TempDir dir;
  const std::string db = (dir.path() / "basketball.mogra").string();
  const std::string build = "MOGRA='" + test::MograBinary() + "' MOGRA_SAMPLES='" + test::SamplesDir().string() +
                            "' bash '" + kSource + "/scripts/build-library.sh' '" + db + "' > '" +
                            (dir.path() / "build.log").string() + "' 2>&1";
  ASSERT_EQ(std::system(build.c_str()), 0) << "scripts/build-library.sh failed; see " << dir.path() / "build.log";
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
    options.sampler.outer_iterations = 3000;  // fixed work, no time limit: deterministic
    options.sampler.time_limit_s = 0;
    options.library.character_take = "06_14";
    auto outcome = RunSynthesis(library.value(), *grammar, problem.value(), options);
    ASSERT_TRUE(outcome.ok()) << outcome.error().message;
    outcome->diagram_marks = DiagramMarks(diagram.value());
    const fs::path out = dir.path() / file.stem();
    ASSERT_TRUE(WriteSynthesis(out.string(), *grammar, outcome.value()).ok());
    const std::vector<Box> boxes = LabelBoxes(test::ReadTextFile(out / "court.svg"));
    EXPECT_GE(boxes.size(), problem->characters.size());  // at least every player's id
    for (size_t i = 0; i < boxes.size(); ++i) {
      for (size_t j = i + 1; j < boxes.size(); ++j) {
        const Box &a = boxes[i], &b = boxes[j];
        EXPECT_FALSE(a.x0 < b.x1 && b.x0 < a.x1 && a.y0 < b.y1 && b.y0 < a.y1)
            << "'" << a.text << "' and '" << b.text << "' overlap";
      }
    }
    ++diagrams;
  }
  EXPECT_EQ(diagrams, 7u);
}

}  // namespace
}  // namespace mogra
