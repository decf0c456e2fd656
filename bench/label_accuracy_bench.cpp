// mogra_bench_labels: clip-label accuracy on Bandai Namco dataset 1 (issue 3, "Accuracy
// benchmark"), leave one style out.
//
// Every locomotion take (walk, run, dash, walk-back, walk-left, walk-right; the content is the
// file name's, "dataset-1_{content}_{style}_{id}.bvh") is read with ReadBvhFile + BuildTakes
// (no database) and cut with the `contacts` segmenter (half cycles) and/or the `speed`
// segmenter. Each clip's ground truth is its file's content. Then, for each of the 15 styles,
// the clips of the 14 others are "confirmed" (a LabelPropagator is built from them) and the
// held-out style's clips get the kNN label. Beside it: the rules (ProposeLabels with
// DirectionReference::kCaptureZ, since Bandai's walk-left/right are world directions), and a
// combined policy: the two agree, or the one with the higher confidence wins (the two
// confidences are not calibrated against each other; on this corpus it does not beat the rules).
//
// Printed per segmenter: per-symbol recall of the three policies, per held-out style accuracy,
// overall clip accuracy, and the confusion matrices (rows ground truth, columns label).
//
// Exit codes: 0 measured, 1 error, 2 bad usage, 77 the corpus is missing (CTest: skipped).
#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "annotate/knn_labels.h"
#include "annotate/rules.h"
#include "annotate/segment_take.h"
#include "bench/bandai_corpus.h"
#include "bench/bench_support.h"
#include "body/body_joints.h"
#include "body/contacts.h"
#include "core/label_choice.h"
#include "importers/bvh_import.h"
#include "importers/bvh_reader.h"

namespace mogra::bench {
namespace {

namespace fs = std::filesystem;

// Columns of the confusion matrices: the contents, then what else a policy may say.
const std::vector<std::string> kColumns = {"walk", "walk-back", "walk-left", "walk-right",
                                           "run",  "dash",      "idle",      "run/dash?"};

struct Options {
  std::string samples;  // corpus root (holds bandai1/) or bandai1 itself
  uint32_t k = 5;
  std::string segmenter = "both";  // contacts, speed or both
  size_t styles = 0;               // 0: all; else the first N styles in name order (smoke test)
  uint32_t feature_samples = 8;
  std::string reference = "capture-z";
  std::string rules_reference = "capture-z";
  std::string rules_session = "style";
  std::string clips_csv;
  bool json = false;
};

int ParseOptions(int argc, char** argv, Options& options) {
  CLI::App app{"mogra label accuracy: kNN propagation and rules, Bandai Namco leave-one-style-out"};
  options.samples = SampleCorpus(MOGRA_BENCH_SOURCE_DIR);
  app.add_option("--samples", options.samples, "corpus root with bandai1/ ($MOGRA_SAMPLES)");
  app.add_option("--k", options.k, "neighbours per vote")->check(CLI::Range(1, 1000));
  app.add_option("--segmenter", options.segmenter, "contacts, speed or both")
      ->check(CLI::IsMember({"contacts", "speed", "both"}));
  app.add_option("--styles", options.styles, "use only the first N styles (0 = all, else >= 2)")
      ->check(CLI::Validator(
          [](const std::string& text) {
            return text == "1" ? std::string("leaving one style out needs two styles") : "";
          },
          "N != 1"));
  app.add_option("--feature-samples", options.feature_samples, "samples per feature profile")
      ->check(CLI::Range(2, 64));
  app.add_option("--reference", options.reference,
                 "kNN feature frame: facing (heading-invariant) or capture-z (adds the heading)")
      ->check(CLI::IsMember({"facing", "capture-z"}));
  app.add_option("--rules-reference", options.rules_reference,
                 "rules: name forward walks by the body's facing or by the capture's +Z (Bandai's "
                 "walk-left/right are world directions)")
      ->check(CLI::IsMember({"facing", "capture-z"}));
  app.add_option("--rules-session", options.rules_session,
                 "rules: the session whose speeds set the thresholds: the held-out style's takes "
                 "together, or each take alone")
      ->check(CLI::IsMember({"style", "take"}));
  app.add_option("--clips-csv", options.clips_csv,
                 "write every clip's measures, truth and labels to this CSV (for tuning)");
  app.add_flag("--json", options.json, "print JSON instead of the tables");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? -1 : 2;
  }
  return 0;
}

// ---------------------------------------------------------------------------------------------
// Corpus

struct TakeFile {
  std::string stem, content, style;
  Take take;
};

std::vector<fs::path> LocomotionFiles(const fs::path& dir) {
  return BandaiFiles(dir, [](const std::string& content) {
    return std::find(kBandaiLocomotion.begin(), kBandaiLocomotion.end(), content) !=
           kBandaiLocomotion.end();
  });
}

// Keeps the files of the first `limit` styles in name order (all when limit is 0).
void LimitStyles(std::vector<fs::path>& files, size_t limit) {
  if (limit == 0) return;
  std::set<std::string> styles;
  for (const fs::path& f : files) styles.insert(ContentAndStyle(f.stem().string()).second);
  std::set<std::string> kept;
  for (const std::string& s : styles) {
    if (kept.size() < limit) kept.insert(s);
  }
  std::erase_if(files, [&](const fs::path& f) {
    return !kept.count(ContentAndStyle(f.stem().string()).second);
  });
}

Result<std::vector<TakeFile>> LoadCorpus(const Options& options) {
  std::vector<fs::path> files = LocomotionFiles(BandaiDir(options.samples));
  LimitStyles(files, options.styles);
  std::vector<TakeFile> takes;
  for (const fs::path& file : files) {
    auto take = ReadTakeFile(file);
    if (!take) return take.error();
    const std::string stem = file.stem().string();
    auto [content, style] = ContentAndStyle(stem);
    takes.push_back({stem, content, style, std::move(*take)});
  }
  return takes;
}

// ---------------------------------------------------------------------------------------------
// Clips, features, predictions

struct ClipRecord {
  size_t take = 0;  // index into the corpus
  ClipRange range;
  std::string rule;
  float rule_confidence = 0.0f;
  std::string knn;
  float knn_confidence = 0.0f;
  std::string combined;
};

struct Dataset {
  std::string segmenter;
  std::vector<ClipRecord> clips;
  std::vector<float> features;         // clips × dim
  std::vector<ClipMeasures> measures;  // the rules' measurements, one per clip
  uint32_t dim = 0;
};

// The held-out style's takes are a new session: the rules label them together
// (LabelSessionTakes), from that session's own speeds, or each take alone (--rules-session take).
Result<Dataset> BuildDataset(const std::vector<TakeFile>& corpus, const Options& options,
                             const std::string& segmenter, const KnnFeatureOptions& features) {
  Dataset data;
  data.segmenter = segmenter;
  data.dim = KnnFeatureDimension(features);
  SegmentTakeOptions segment;
  segment.method = *SegmentMethodFromName(segmenter);
  segment.rules.reference = options.rules_reference == "capture-z" ? DirectionReference::kCaptureZ
                                                                   : DirectionReference::kFacing;
  std::vector<TakeSegmentation> segmentations;
  segmentations.reserve(corpus.size());
  for (const TakeFile& file : corpus) {
    auto segmentation = SegmentTake(file.take, segment);
    if (!segmentation) {
      return MakeError(segmentation.error().code, file.stem + ": " + segmentation.error().message);
    }
    segmentations.push_back(std::move(*segmentation));
  }
  if (options.rules_session == "style") {
    std::map<std::string, std::vector<TakeSegmentation*>> sessions;
    for (size_t t = 0; t < corpus.size(); ++t)
      sessions[corpus[t].style].push_back(&segmentations[t]);
    for (const auto& [style, takes] : sessions) LabelSessionTakes(takes, segment.rules);
  }
  for (size_t t = 0; t < corpus.size(); ++t) {
    const TakeSegmentation& segmentation = segmentations[t];
    auto rows = ClipFeatures(corpus[t].take, segmentation.feet, segmentation.ranges, features);
    if (!rows) return MakeError(rows.error().code, corpus[t].stem + ": " + rows.error().message);
    for (const LabelProposal& p : segmentation.proposals) {
      data.clips.push_back({t, p.range, p.symbol, p.confidence, {}, 0.0f, {}});
      data.measures.push_back(p.measures);
    }
    if (data.clips.size() * data.dim != data.features.size() + rows->size()) {
      return MakeError(ErrorCode::kInternal, corpus[t].stem + ": rules skipped a clip");
    }
    data.features.insert(data.features.end(), rows->begin(), rows->end());
  }
  return data;
}

// Leave one style out: the other styles' clips are confirmed, the held-out style is predicted.
Status PredictLeaveOneStyleOut(const std::vector<TakeFile>& corpus, const KnnFeatureOptions& fo,
                               uint32_t k, Dataset& data) {
  std::set<std::string> styles;
  for (const TakeFile& f : corpus) styles.insert(f.style);
  for (const std::string& held_out : styles) {
    std::vector<float> confirmed, queries;
    std::vector<std::string> symbols;
    std::vector<size_t> held;
    for (size_t c = 0; c < data.clips.size(); ++c) {
      const TakeFile& file = corpus[data.clips[c].take];
      const auto row = data.features.begin() + static_cast<std::ptrdiff_t>(c * data.dim);
      auto& target = file.style == held_out ? queries : confirmed;
      target.insert(target.end(), row, row + data.dim);
      if (file.style == held_out) {
        held.push_back(c);
      } else {
        symbols.push_back(file.content);
      }
    }
    LabelPropagator propagator;
    MOGRA_TRY(propagator.Build(confirmed, symbols, fo));
    auto predictions = propagator.PredictAll(queries, k);
    if (!predictions) return predictions.error();
    for (size_t i = 0; i < held.size(); ++i) {
      data.clips[held[i]].knn = (*predictions)[i].symbol;
      data.clips[held[i]].knn_confidence = (*predictions)[i].confidence;
    }
  }
  // Combined: agreement, or the more confident of the two.
  for (ClipRecord& clip : data.clips) {
    clip.combined = clip.knn_confidence >= clip.rule_confidence ? clip.knn : clip.rule;
  }
  return Status::Ok();
}

// ---------------------------------------------------------------------------------------------
// Scores

using Confusion = std::map<std::string, std::map<std::string, int>>;  // truth → label → clips

struct Policy {
  std::string name;
  std::string ClipRecord::*label;
};
const std::vector<Policy> kPolicies = {
    {"kNN", &ClipRecord::knn}, {"rules", &ClipRecord::rule}, {"combined", &ClipRecord::combined}};

// An undecided label ("run/dash?") is never correct, even when the truth is a candidate; it is
// counted apart too (undecided), and how often its candidates hold the truth (covered).
struct Score {
  int clips = 0, correct = 0, undecided = 0, covered = 0;
  double Rate() const { return clips ? static_cast<double>(correct) / clips : 0.0; }
  double UndecidedRate() const { return clips ? static_cast<double>(undecided) / clips : 0.0; }
};

struct Scores {
  std::map<std::string, std::map<std::string, Score>> by_symbol;  // policy → truth → score
  std::map<std::string, std::map<std::string, Score>> by_style;   // policy → style → score
  std::map<std::string, Score> overall;                           // policy → score
  std::map<std::string, Confusion> confusion;                     // policy → matrix
};

Scores Evaluate(const std::vector<TakeFile>& corpus, const Dataset& data) {
  Scores s;
  for (const ClipRecord& clip : data.clips) {
    const TakeFile& file = corpus[clip.take];
    for (const Policy& p : kPolicies) {
      const std::string& label = clip.*p.label;
      const bool hit = label == file.content;
      const bool undecided = IsUndecidedLabel(label);
      const std::vector<std::string> candidates = LabelCandidates(label);
      const bool covered = undecided && std::find(candidates.begin(), candidates.end(),
                                                  file.content) != candidates.end();
      for (Score* score : {&s.by_symbol[p.name][file.content], &s.by_style[p.name][file.style],
                           &s.overall[p.name]}) {
        ++score->clips;
        score->correct += hit;
        score->undecided += undecided;
        score->covered += covered;
      }
      ++s.confusion[p.name][file.content][label];
    }
  }
  return s;
}

void PrintSymbolTable(const Scores& s) {
  std::printf("%-12s %6s %9s %9s %9s\n", "content", "clips", "kNN", "rules", "combined");
  for (const std::string& content : kBandaiLocomotion) {
    const auto& knn = s.by_symbol.at("kNN");
    if (!knn.count(content)) continue;
    std::printf("%-12s %6d", content.c_str(), knn.at(content).clips);
    for (const Policy& p : kPolicies)
      std::printf(" %9.3f", s.by_symbol.at(p.name).at(content).Rate());
    std::printf("\n");
  }
  std::printf("%-12s %6d", "overall", s.overall.at("kNN").clips);
  for (const Policy& p : kPolicies)
    std::printf(" %s %.3f", p.name.c_str(), s.overall.at(p.name).Rate());
  std::printf("\n");
  const Score& rules = s.overall.at("rules");
  std::printf(
      "rules undecided %d / %d = %.3f (the truth among the candidates: %d); decided "
      "clips right: %.3f\n",
      rules.undecided, rules.clips, rules.UndecidedRate(), rules.covered,
      rules.clips > rules.undecided
          ? static_cast<double>(rules.correct) / (rules.clips - rules.undecided)
          : 0.0);
}

void PrintStyleTable(const Scores& s) {
  std::printf("\n%-14s %6s %9s %9s %9s   (held-out style: accuracy)\n", "style", "clips", "kNN",
              "rules", "combined");
  for (const auto& [style, score] : s.by_style.at("kNN")) {
    std::printf("%-14s %6d", style.c_str(), score.clips);
    for (const Policy& p : kPolicies) std::printf(" %9.3f", s.by_style.at(p.name).at(style).Rate());
    std::printf("\n");
  }
}

// Labels outside kColumns (none today) would be counted in "other".
void PrintConfusion(const std::string& policy, const Confusion& matrix) {
  std::printf("\nconfusion, %s (rows ground truth, columns label)\n%-12s", policy.c_str(), "");
  for (const std::string& c : kColumns) std::printf(" %10s", c.c_str());
  std::printf(" %10s\n", "other");
  for (const auto& [truth, row] : matrix) {
    std::printf("%-12s", truth.c_str());
    int other = 0;
    for (const auto& [label, n] : row) {
      if (std::find(kColumns.begin(), kColumns.end(), label) == kColumns.end()) other += n;
    }
    for (const std::string& c : kColumns) std::printf(" %10d", row.count(c) ? row.at(c) : 0);
    std::printf(" %10d\n", other);
  }
}

void PrintReport(const Options& options, size_t files, const Dataset& data, const Scores& s) {
  std::printf("\n== segmenter %s: %zu clips from %zu files, k = %u, feature %u dims (%s, N = %u)\n",
              data.segmenter.c_str(), data.clips.size(), files, options.k, data.dim,
              options.reference.c_str(), options.feature_samples);
  std::printf("leave one style out; rules = LabelSession, %s reference, session = %s\n\n",
              options.rules_reference.c_str(),
              options.rules_session == "style" ? "the held-out style's takes" : "each take");
  PrintSymbolTable(s);
  PrintStyleTable(s);
  for (const Policy& p : kPolicies) PrintConfusion(p.name, s.confusion.at(p.name));
}

nlohmann::json ScoresJson(const std::map<std::string, Score>& scores) {
  nlohmann::json json = nlohmann::json::object();
  for (const auto& [name, score] : scores) {
    json[name] = {{"clips", score.clips},
                  {"correct", score.correct},
                  {"accuracy", score.Rate()},
                  {"undecided", score.undecided},
                  {"undecided_covering_truth", score.covered}};
  }
  return json;
}

nlohmann::json ReportJson(const Options& options, size_t files, const Dataset& data,
                          const Scores& s) {
  nlohmann::json json = {
      {"segmenter", data.segmenter},   {"files", files},
      {"clips", data.clips.size()},    {"k", options.k},
      {"feature_dimension", data.dim}, {"feature_samples", options.feature_samples},
      {"reference", options.reference}};
  for (const Policy& p : kPolicies) {
    json["overall"][p.name] = ScoresJson({{"all", s.overall.at(p.name)}})["all"];
    json["per_symbol"][p.name] = ScoresJson(s.by_symbol.at(p.name));
    json["per_style"][p.name] = ScoresJson(s.by_style.at(p.name));
    json["confusion"][p.name] = s.confusion.at(p.name);
  }
  return json;
}

// One row per clip: what the rules measured, the truth and each policy's label.
void WriteClipsCsv(const std::string& path, const std::vector<TakeFile>& corpus,
                   const Dataset& data) {
  std::ofstream out(path + "." + data.segmenter + ".csv");
  out << "file,style,truth,first,end,speed,leg_length,froude_speed,flight,stride_flight,direction,"
         "heading,"
         "turn,rule,rule_confidence,knn\n";
  for (size_t c = 0; c < data.clips.size(); ++c) {
    const ClipRecord& clip = data.clips[c];
    const ClipMeasures& m = data.measures[c];
    const TakeFile& file = corpus[clip.take];
    out << file.stem << ',' << file.style << ',' << file.content << ',' << clip.range.first << ','
        << clip.range.end << ',' << m.speed << ',' << m.leg_length << ',' << m.froude_speed << ','
        << m.flight_fraction << ',' << m.stride_flight_fraction << ',' << m.direction_degrees << ','
        << m.heading_degrees << ',' << m.turn_degrees_per_second << ',' << clip.rule << ','
        << clip.rule_confidence << ',' << clip.knn << '\n';
  }
}

// ---------------------------------------------------------------------------------------------
// Main

int Run(const Options& options) {
  std::cerr << "[bench] reading " << BandaiDir(options.samples).string() << "\n";
  auto corpus = LoadCorpus(options);
  if (!corpus) {
    std::cerr << "error: " << corpus.error().message << "\n";
    return 1;
  }
  if (corpus->empty()) {
    std::cerr << "no Bandai Namco locomotion files under '" << options.samples
              << "' (set MOGRA_SAMPLES or --samples)\n";
    return kExitSkip;
  }
  KnnFeatureOptions features;
  features.samples = options.feature_samples;
  features.reference = options.reference == "capture-z" ? DirectionReference::kCaptureZ
                                                        : DirectionReference::kFacing;
  std::vector<std::string> segmenters = {"contacts", "speed"};
  if (options.segmenter != "both") segmenters = {options.segmenter};
  nlohmann::json json = nlohmann::json::array();
  for (const std::string& segmenter : segmenters) {
    std::cerr << "[bench] segmenter " << segmenter << "\n";
    auto data = BuildDataset(*corpus, options, segmenter, features);
    Status predicted =
        data ? PredictLeaveOneStyleOut(*corpus, features, options.k, *data) : Status(data.error());
    if (!predicted) {
      std::cerr << "error: " << predicted.error().message << "\n";
      return 1;
    }
    const Scores scores = Evaluate(*corpus, *data);
    if (!options.clips_csv.empty()) WriteClipsCsv(options.clips_csv, *corpus, *data);
    if (options.json) {
      json.push_back(ReportJson(options, corpus->size(), *data, scores));
    } else {
      PrintReport(options, corpus->size(), *data, scores);
    }
  }
  if (options.json) std::cout << json.dump(2) << "\n";
  return 0;
}

}  // namespace
}  // namespace mogra::bench

int main(int argc, char** argv) {
  return mogra::bench::GuardedMain(
      "mogra_bench_labels", argc, argv, [](int arg_count, char** args) {
        mogra::bench::Options options;
        if (const int parsed = mogra::bench::ParseOptions(arg_count, args, options); parsed != 0) {
          return parsed < 0 ? 0 : parsed;
        }
        return mogra::bench::Run(options);
      });
}
