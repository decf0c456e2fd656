// agreement (two annotators' label tracks compared), tracks (the label tracks in use).
#include <cstdio>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/context.h"
#include "cli/output.h"
#include "db/clips.h"
#include "db/track_agreement.h"

namespace mogra::cli {
namespace {

struct AgreementArgs {
  std::vector<std::string> who, takes;
  uint32_t tolerance = AgreementOptions().boundary_tolerance;
  uint32_t min_frames = AgreementOptions().min_disagreement_frames;
  bool confirmed = false, json = false;
};

std::string Category(const std::string& symbol) {
  return symbol.empty() ? "(unlabelled)" : symbol;
}

std::string KappaText(const Kappa& kappa) {
  return kappa.kappa ? FormatFixed(*kappa.kappa, 3) : "undefined";
}

std::string TakeList(const std::vector<int64_t>& ids) {
  std::string text;
  for (size_t i = 0; i < ids.size() && i < 8; ++i)
    text += (i ? " take:" : "take:") + std::to_string(ids[i]);
  if (ids.size() > 8) text += " … (" + std::to_string(ids.size()) + " in all)";
  return text;
}

void PrintAgreement(const TrackAgreement& agreement, const AgreementArgs& args) {
  const AgreementReport& r = agreement.report;
  const std::string a = TrackName(agreement.track_a), b = TrackName(agreement.track_b);
  std::printf("agreement of A = %s and B = %s over %zu take(s), %llu frames (%s clips)\n",
              a.c_str(), b.c_str(), r.takes, static_cast<unsigned long long>(r.frames),
              agreement.confirmed_only ? "confirmed" : "all");
  for (const auto& [name, takes] :
       {std::pair{&a, &agreement.only_a}, std::pair{&b, &agreement.only_b}}) {
    if (takes->empty()) continue;
    std::printf("left out, labelled by %s only: %s\n", name->c_str(), TakeList(*takes).c_str());
  }
  std::printf("\nCohen's kappa over frames: %s", KappaText(r.overall).c_str());
  if (r.overall.kappa) {
    std::printf(" (observed %s, chance %s; %llu of %llu frames agree)\n",
                FormatFixed(r.overall.observed, 3).c_str(),
                FormatFixed(r.overall.chance, 3).c_str(),
                static_cast<unsigned long long>(r.agreed_frames),
                static_cast<unsigned long long>(r.frames));
  } else {
    std::printf(": %s\n", r.overall.undefined_reason.c_str());
  }
  std::printf(
      "unlabelled frames (no clip of that track) are a category of their own, (unlabelled)\n");
  if (r.overlap_frames_a || r.overlap_frames_b) {
    std::printf("overlapping clips: %llu frames of A, %llu of B (the later clip's label counts)\n",
                static_cast<unsigned long long>(r.overlap_frames_a),
                static_cast<unsigned long long>(r.overlap_frames_b));
  }
  Table table({"CATEGORY", "A FRAMES", "B FRAMES", "BOTH", "KAPPA"});
  std::vector<std::string> reasons;
  for (const CategoryAgreement& c : r.categories) {
    table.AddRow({Category(c.symbol), std::to_string(c.frames_a), std::to_string(c.frames_b),
                  std::to_string(c.frames_both), KappaText(c.kappa)});
    if (!c.kappa.kappa) reasons.push_back(Category(c.symbol) + ": " + c.kappa.undefined_reason);
  }
  std::printf("\n%s", table.Render({1, 2, 3, 4}).c_str());
  for (const std::string& reason : reasons)
    std::printf("  kappa undefined for %s\n", reason.c_str());

  const BoundaryAgreement& bd = r.boundaries;
  std::printf(
      "\nboundaries (clip starts and ends, not the take's own; matched one to one within %u "
      "frames): A %zu, B %zu, matched %zu, unmatched A %zu, B %zu\n",
      bd.tolerance, bd.boundaries_a, bd.boundaries_b, bd.matched, bd.unmatched_a, bd.unmatched_b);
  if (bd.mean_frames) {
    std::printf("  matched |B - A|: mean %s frames, p90 %u frames; B - A on average %s frames\n",
                FormatFixed(*bd.mean_frames, 2).c_str(), *bd.p90_frames,
                FormatFixed(*bd.mean_signed_frames, 2).c_str());
  }

  std::printf("\ndisagreements: %zu run(s), %llu frames", r.disagreements.size(),
              static_cast<unsigned long long>(r.disagreement_frames));
  if (r.unlisted_disagreements) {
    std::printf(" (%zu shorter than --min-frames %u not listed)", r.unlisted_disagreements,
                args.min_frames);
  }
  std::printf("\n");
  if (r.disagreements.empty()) return;
  Table list({"TAKE", "FIRST", "END", "FRAMES", "A: " + a, "B: " + b});
  for (const Disagreement& d : r.disagreements) {
    list.AddRow({"take:" + std::to_string(d.take_id), std::to_string(d.first),
                 std::to_string(d.end), std::to_string(d.frames()), Category(d.label_a),
                 Category(d.label_b)});
  }
  std::fputs(list.Render({1, 2, 3}).c_str(), stdout);
  std::printf(
      "open them one by one in the annotator: mogra annotate, then "
      "http://127.0.0.1:8080/?track=%s&compare=%s (D / Shift+D step through them)\n",
      a.c_str(), b.c_str());
}

int RunAgreement(Library& library, const AgreementArgs& args) {
  if (args.who.size() != 2) {
    return ReportError(UsageError("agreement compares two tracks: give --who A --who B (found " +
                                  std::to_string(args.who.size()) +
                                  "); 'default' is the default "
                                  "track, mogra tracks lists them"));
  }
  TrackAgreementQuery query;
  for (size_t i = 0; i < 2; ++i) {
    auto track = ParseTrack(args.who[i]);
    if (!track) return ReportError(UsageError("--who: " + track.error().message));
    (i == 0 ? query.track_a : query.track_b) = *track;
  }
  for (const std::string& text : args.takes) {
    auto take = TakeArg(text);
    if (!take) return ReportError(take.error());
    query.takes.push_back(*take);
  }
  query.confirmed_only = args.confirmed;
  query.options.boundary_tolerance = args.tolerance;
  query.options.min_disagreement_frames = args.min_frames;
  auto agreement = CompareTracks(library, query);
  if (!agreement) return ReportError(agreement.error());
  if (args.json) {
    std::printf("%s\n", TrackAgreementJson(*agreement).dump(2).c_str());
  } else {
    PrintAgreement(*agreement, args);
  }
  return kExitOk;
}

int RunTracks(Library& library, bool json) {
  auto tracks = ListTracks(library);
  if (!tracks) return ReportError(tracks.error());
  if (json) {
    std::printf("%s\n", TracksJson(*tracks).dump(2).c_str());
    return kExitOk;
  }
  Table table({"TRACK", "CLIPS", "CONFIRMED", "TAKES"});
  for (const TrackUse& t : *tracks) {
    table.AddRow({TrackName(t.annotator), std::to_string(t.clips), std::to_string(t.confirmed),
                  std::to_string(t.takes)});
  }
  std::fputs(table.Render({1, 2, 3}).c_str(), stdout);
  return kExitOk;
}

}  // namespace

void RegisterAgreementCommands(CLI::App& app, Context& context) {
  auto args = std::make_shared<AgreementArgs>();
  CLI::App* agreement = AddDatabaseCommand(
      app, context, "agreement",
      "Agreement of two annotators' label tracks on the same takes: Cohen's kappa over frames "
      "(overall and per symbol; unlabelled frames are a category of their own), boundary "
      "agreement, and the list of disagreements",
      [args](Library& library) { return RunAgreement(library, *args); });
  agreement
      ->add_option("--who", args->who,
                   "A track to compare, twice: --who A --who B (an annotator's track, as labelled "
                   "with --track NAME, or 'default')")
      ->required();
  agreement->add_option("--take", args->takes,
                        "Compare these takes (repeatable; default: every take both tracks have "
                        "clips on)");
  agreement
      ->add_option("--tolerance", args->tolerance,
                   "Boundaries farther apart than this many frames do not match")
      ->capture_default_str();
  agreement
      ->add_option("--min-frames", args->min_frames,
                   "List only disagreements at least this many frames long (all are counted)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  agreement->add_flag("--confirmed", args->confirmed,
                      "Compare confirmed clips only (proposals count as unlabelled frames)");
  agreement->add_flag("--json", args->json, "Print the report as JSON (docs/json.md)");

  auto tracks_json = std::make_shared<bool>(false);
  CLI::App* tracks = AddDatabaseCommand(
      app, context, "tracks", "The label tracks in use: clips, confirmed clips and takes of each",
      [tracks_json](Library& library) { return RunTracks(library, *tracks_json); });
  tracks->add_flag("--json", *tracks_json, "Print JSON");
}

}  // namespace mogra::cli
