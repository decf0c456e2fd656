#include "tests/db/sample_databases.h"

#include <cstdlib>
#include <memory>
#include <nlohmann/json.hpp>

#include "tests/support/test_support.h"

namespace mogra::test {
namespace {

namespace fs = std::filesystem;

struct Built {
  TempDir dir;
  SampleDatabases databases;
};

std::string BuildSmall(const fs::path& dir, std::string& error) {
  const auto fail = [&error](std::string why) {
    error = std::move(why);
    return std::string();
  };
  const auto files = SampleBvhFiles();
  const std::string small = (dir / "small.mogra").string();
  if (RunProcess({MograBinary(), "init", small}).exit_code != 0) return fail("init failed");
  std::vector<std::string> import{"import"};
  for (size_t i = 0; i < files.size() && import.size() <= 16; i += files.size() / 16)
    import.push_back(files[i].string());
  Outcome step = Mogra(small, import);
  if (step.exit_code != 0) return fail("import: " + step.out);
  step = Mogra(small, {"segment", "--all", "--method", "speed"});
  if (step.exit_code != 0) return fail("segment: " + step.out);
  const nlohmann::json clips =
      nlohmann::json::parse(Mogra(small, {"query", "--json"}).out, nullptr, false);
  std::vector<std::string> confirm{"confirm"};
  for (size_t i = 0; clips.is_array() && i < clips.size(); i += 3)
    confirm.push_back("clip:" + std::to_string(clips[i]["id"].get<int64_t>()));
  if (confirm.size() < 5) return fail("too few clips to confirm");
  step = Mogra(small, confirm);
  if (step.exit_code != 0) return fail("confirm: " + step.out);
  return small;
}

std::string BuildLibrary(const fs::path& dir, std::string& error) {
  const std::string library = (dir / "basketball.mogra").string();
  const std::string log = (dir / "build-library.log").string();
  const std::string command = "MOGRA='" + MograBinary() + "' MOGRA_SAMPLES='" +
                              SamplesDir().string() +
                              "' bash '" MOGRA_SOURCE_DIR "/scripts/build-library.sh' '" + library +
                              "' > '" + log + "' 2>&1";
  if (std::system(command.c_str()) != 0) {
    error = "scripts/build-library.sh failed: see " + log;
    return "";
  }
  return library;
}

}  // namespace

const SampleDatabases* GetSampleDatabases() {
  static const std::unique_ptr<Built> built = []() -> std::unique_ptr<Built> {
    if (SampleBvhFiles().size() < 16) return nullptr;
    auto b = std::make_unique<Built>();
    b->databases.dir = b->dir.path();
    b->databases.small = BuildSmall(b->dir.path(), b->databases.error);
    if (!b->databases.small.empty())
      b->databases.library = BuildLibrary(b->dir.path(), b->databases.error);
    return b;
  }();
  return built ? &built->databases : nullptr;
}

void CopyDatabase(const fs::path& from, const fs::path& to, bool link) {
  fs::create_directories(to / "takes");
  for (const auto& entry : fs::directory_iterator(from)) {
    if (entry.is_regular_file()) fs::copy_file(entry.path(), to / entry.path().filename());
  }
  for (const auto& entry : fs::directory_iterator(from / "takes")) {
    if (link) {
      fs::create_hard_link(entry.path(), to / "takes" / entry.path().filename());
    } else {
      fs::copy_file(entry.path(), to / "takes" / entry.path().filename());
    }
  }
  if (fs::exists(from / "index"))
    fs::copy(from / "index", to / "index", fs::copy_options::recursive);
}

Outcome Mogra(const std::string& db, std::vector<std::string> args,
              std::optional<std::chrono::microseconds> kill_after) {
  args.insert(args.begin(), {MograBinary(), "--db", db});
  ProcessOptions options;
  options.env = {"MOGRA_USER=test"};
  options.kill_after = kill_after;
  return RunProcess(args, options);
}

}  // namespace mogra::test
