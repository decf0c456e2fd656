// Output helpers for the mogra command: aligned tables, JSON, progress on stderr.
// Formatting only; no behaviour lives here.
#pragma once

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/result.h"
#include "db/clips.h"

namespace mogra::cli {

// Exit codes shared by every command.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;  // the command ran and something failed
inline constexpr int kExitUsage = 2;    // bad arguments
inline constexpr int kExitInterrupted =
    130;  // stopped by Ctrl-C (128 + SIGINT, as shells report it)

class Table {
 public:
  explicit Table(std::vector<std::string> headers) : headers_(std::move(headers)) {}
  void AddRow(std::vector<std::string> cells) { rows_.push_back(std::move(cells)); }
  // Columns listed in `right_aligned` (numbers) are padded on the left.
  std::string Render(const std::vector<size_t>& right_aligned = {}) const;

 private:
  std::vector<std::string> headers_;
  std::vector<std::vector<std::string>> rows_;
};

// A progress bar on stderr, drawn only when stderr is a terminal.
class Progress {
 public:
  explicit Progress(std::string label);
  ~Progress();
  void Update(uint64_t done, uint64_t total, const std::string& detail = {});
  // Ends the bar's line, so that what is printed next starts on its own line.
  void Finish();
  bool interactive() const { return interactive_; }

 private:
  std::string label_;
  bool interactive_;
  bool drawn_ = false;
};

// Prints "mogra: error: <message>" to stderr and returns the exit code for it.
int ReportError(const Error& error);

// An output file named on the command line (-o, labels export FILE): refuses a folder (an
// existing directory, or a name ending in '/') and a missing parent folder, unless
// `create_parents` (--parents), which creates it. Messages say what to do instead.
Status CheckOutputFile(const std::string& path, bool create_parents);
// CheckOutputFile, then WriteFileAtomically.
Status WriteOutputFile(const std::string& path, std::string_view contents, bool create_parents);

// Sizes in MB (10^6 bytes) everywhere: what `ls -l --si`, file managers and the import summary
// show.
std::string FormatBytes(uint64_t bytes);
// Fixed decimals; a value that rounds to zero prints as 0 (never "-0.000").
std::string FormatFixed(double value, int decimals);

// "relation:1 pass->catch clip:8 (frame 30) -> clip:9 (frame 37): dt 0.233 s, partner at x 0.680 m
// (left), z -0.970 m (ahead), heading 54.2 deg": one form for `relate` and `clip show`.
std::string FormatRelation(const Relation& relation);

}  // namespace mogra::cli
