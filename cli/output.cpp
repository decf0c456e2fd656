#include "cli/output.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "core/file_io.h"

namespace mogra::cli {

std::string Table::Render(const std::vector<size_t>& right_aligned) const {
  std::vector<size_t> widths(headers_.size(), 0);
  for (size_t c = 0; c < headers_.size(); ++c) widths[c] = headers_[c].size();
  for (const auto& row : rows_) {
    for (size_t c = 0; c < row.size() && c < widths.size(); ++c)
      widths[c] = std::max(widths[c], row[c].size());
  }
  auto render_row = [&](const std::vector<std::string>& cells) {
    std::string line;
    for (size_t c = 0; c < widths.size(); ++c) {
      const std::string& cell = c < cells.size() ? cells[c] : std::string();
      const bool right =
          std::find(right_aligned.begin(), right_aligned.end(), c) != right_aligned.end();
      const std::string pad(widths[c] - std::min(widths[c], cell.size()), ' ');
      if (c > 0) line += "  ";
      line += right ? pad + cell : (c + 1 == widths.size() ? cell : cell + pad);
    }
    return line + "\n";
  };
  std::string out = render_row(headers_);
  for (const auto& row : rows_) out += render_row(row);
  return out;
}

Progress::Progress(std::string label)
    : label_(std::move(label)), interactive_(::isatty(STDERR_FILENO) != 0) {}

Progress::~Progress() {
  Finish();
}

void Progress::Finish() {
  if (drawn_) std::fputc('\n', stderr);
  drawn_ = false;
}

void Progress::Update(uint64_t done, uint64_t total, const std::string& detail) {
  if (!interactive_ || total == 0) return;
  constexpr int kWidth = 30;
  const double fraction = std::min(1.0, static_cast<double>(done) / static_cast<double>(total));
  const int filled = static_cast<int>(fraction * kWidth);
  std::string bar(static_cast<size_t>(filled), '#');
  bar.append(static_cast<size_t>(kWidth - filled), '.');
  std::fprintf(stderr, "\r%s [%s] %3d%% %s\x1b[K", label_.c_str(), bar.c_str(),
               static_cast<int>(fraction * 100), detail.c_str());
  std::fflush(stderr);
  drawn_ = true;
}

int ReportError(const Error& error) {
  std::fprintf(stderr, "mogra: error: %s\n", error.message.c_str());
  return error.code == ErrorCode::kInvalidInput && error.message.find("usage") == 0 ? kExitUsage
                                                                                    : kExitFailure;
}

Status CheckOutputFile(const std::string& path, bool create_parents) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty())
    return MakeError(ErrorCode::kInvalidInput, "usage: the output file name is empty");
  if (path.back() == '/' || fs::is_directory(path, ec)) {
    return MakeError(ErrorCode::kInvalidInput,
                     "usage: '" + path +
                         "' is a folder, not a file name: give the file to write, e.g. " +
                         (fs::path(path) / "take.bvh").lexically_normal().string());
  }
  const fs::path parent = fs::path(path).parent_path();
  if (parent.empty() || fs::is_directory(parent, ec)) return Status::Ok();
  if (fs::exists(parent, ec)) {
    return MakeError(ErrorCode::kIo,
                     "cannot write '" + path + "': '" + parent.string() + "' is not a folder");
  }
  if (!create_parents) {
    return MakeError(ErrorCode::kNotFound, "cannot write '" + path + "': the folder '" +
                                               parent.string() +
                                               "' does not exist (create it, or pass --parents)");
  }
  if (!fs::create_directories(parent, ec) && ec) {
    return MakeError(ErrorCode::kIo,
                     "cannot create the folder '" + parent.string() + "': " + ec.message());
  }
  return Status::Ok();
}

Status WriteOutputFile(const std::string& path, std::string_view contents, bool create_parents) {
  MOGRA_TRY(CheckOutputFile(path, create_parents));
  return WriteFileAtomically(path, contents);
}

std::string FormatBytes(uint64_t bytes) {
  char buffer[32];
  if (bytes < 1000) {
    std::snprintf(buffer, sizeof buffer, "%llu B", static_cast<unsigned long long>(bytes));
  } else if (bytes < uint64_t{1000} * 1000) {
    std::snprintf(buffer, sizeof buffer, "%.1f kB", bytes / 1e3);
  } else {
    std::snprintf(buffer, sizeof buffer, "%.1f MB", bytes / 1e6);
  }
  return buffer;
}

std::string FormatFixed(double value, int decimals) {
  char buffer[64];
  std::snprintf(buffer, sizeof buffer, "%.*f", decimals, value);
  // printf keeps the sign of a negative value that rounds to zero: "-0.000".
  if (buffer[0] == '-' && std::strspn(buffer + 1, "0.") == std::strlen(buffer + 1))
    return buffer + 1;
  return buffer;
}

std::string FormatRelation(const Relation& r) {
  const auto frame = [](const std::optional<uint32_t>& f) {
    return f ? std::to_string(*f) : std::string("-");
  };
  return "relation:" + std::to_string(r.id) + " " + r.kind + " clip:" + std::to_string(r.clip_a) +
         " (frame " + frame(r.frame_a) + ") -> clip:" + std::to_string(r.clip_b) + " (frame " +
         frame(r.frame_b) + "): dt " + FormatFixed(r.dt, 3) + " s, partner at x " +
         FormatFixed(r.rel_x, 3) + " m (left), z " + FormatFixed(r.rel_z, 3) +
         " m (ahead), heading " + FormatFixed(r.rel_heading * 180.0 / M_PI, 1) + " deg";
}

}  // namespace mogra::cli
