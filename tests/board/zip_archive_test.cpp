// ZipArchive: the entries read back with libzip, deflated, stamped, and the bad names refused.
#include <gtest/gtest.h>
#include <zip.h>

#include <string>

#include "board/zip_archive.h"

namespace mogra {
namespace {

std::string ReadEntry(zip_t* archive, const char* name) {
  zip_stat_t stat;
  if (zip_stat(archive, name, 0, &stat) != 0) return "<missing>";
  zip_file_t* file = zip_fopen(archive, name, 0);
  std::string out(stat.size, '\0');
  const zip_int64_t n = zip_fread(file, out.data(), out.size());
  zip_fclose(file);
  out.resize(n > 0 ? static_cast<size_t>(n) : 0);
  return out;
}

TEST(ZipArchive, EntriesReadBackDeflated) {
  std::string big(100000, 'x');
  for (size_t i = 0; i < big.size(); i += 7) big[i] = static_cast<char>('a' + i % 26);
  const std::string small = "HIERARCHY\nROOT Hips\n";
  std::vector<ZipEntry> entries = {{"A1.bvh", big}, {"D1.bvh", small}, {"empty.txt", ""}};
  auto zip = ZipArchive(entries, 1700000000);
  ASSERT_TRUE(zip.ok()) << zip.error().message;
  EXPECT_LT(zip->size(), big.size() / 2);  // deflated
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(zip->data(), zip->size(), 0, &error);
  ASSERT_NE(source, nullptr);
  zip_t* archive = zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error);
  ASSERT_NE(archive, nullptr) << zip_error_strerror(&error);
  EXPECT_EQ(zip_get_num_entries(archive, 0), 3);
  EXPECT_EQ(ReadEntry(archive, "A1.bvh"), big);
  EXPECT_EQ(ReadEntry(archive, "D1.bvh"), small);
  EXPECT_EQ(ReadEntry(archive, "empty.txt"), "");
  zip_stat_t stat;
  ASSERT_EQ(zip_stat(archive, "A1.bvh", 0, &stat), 0);
  EXPECT_EQ(stat.comp_method, ZIP_CM_DEFLATE);
  // DOS time has 2 s resolution and no time zone: within a day of the stamp.
  EXPECT_NEAR(static_cast<double>(stat.mtime), 1700000000.0, 86400.0);
  zip_close(archive);
  zip_error_fini(&error);
}

TEST(ZipArchive, RefusesEmptyAndRepeatedNames) {
  std::vector<ZipEntry> repeated = {{"A1.bvh", "a"}, {"A1.bvh", "b"}};
  auto a = ZipArchive(repeated, 0);
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("repeated"), std::string::npos);
  std::vector<ZipEntry> empty_name = {{"", "a"}};
  EXPECT_FALSE(ZipArchive(empty_name, 0).ok());
  auto none = ZipArchive({}, 0);
  ASSERT_TRUE(none.ok());  // an empty archive is valid: its end record
  EXPECT_EQ(none->size(), 22u);
  zip_error_t error;
  zip_error_init(&error);
  zip_source_t* source = zip_source_buffer_create(none->data(), none->size(), 0, &error);
  zip_t* archive = zip_open_from_source(source, ZIP_RDONLY, &error);
  ASSERT_NE(archive, nullptr) << zip_error_strerror(&error);
  EXPECT_EQ(zip_get_num_entries(archive, 0), 0);
  zip_close(archive);
  zip_error_fini(&error);
}

}  // namespace
}  // namespace mogra
