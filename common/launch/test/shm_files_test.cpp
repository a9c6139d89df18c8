#include <gtest/gtest.h>
#include <fcntl.h>
#include <sys/mman.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "common/launch/shm_files.hpp"

namespace argus::launch {
namespace {
namespace fs = std::filesystem;

std::string shm_path(const std::string& tag) {
  return "/dev/shm/argus_test_" + std::to_string(::getpid()) + "_" + tag;
}

TEST(ShmFiles, UnusedFilesAndTheirCompanionsAreRemovedMappedOnesKept) {
  const std::string unused = shm_path("unused");
  const std::string mapped = shm_path("mapped");
  for (const auto& f : {unused, unused + "_el", mapped}) std::ofstream(f) << "x";
  const std::string sem = "/dev/shm/sem." + fs::path(unused).filename().string() + "_mutex";
  std::ofstream(sem) << "x";

  const int fd = ::open(mapped.c_str(), O_RDWR);
  ASSERT_GE(fd, 0);
  void* p = ::mmap(nullptr, 1, PROT_READ, MAP_SHARED, fd, 0);
  ASSERT_NE(p, MAP_FAILED);
  EXPECT_EQ(mapped_shm_files(::getpid()).count(mapped), 1u);
  EXPECT_EQ(shm_files_in_use().count(mapped), 1u);

  const auto removed = remove_unused_shm_files({unused, mapped});
  EXPECT_FALSE(fs::exists(unused));
  EXPECT_FALSE(fs::exists(unused + "_el"));
  EXPECT_FALSE(fs::exists(sem));
  EXPECT_TRUE(fs::exists(mapped));  // someone (this test) maps it
  EXPECT_EQ(removed.count(mapped), 0u);

  // Not counting this process, the mapped file is garbage too.
  EXPECT_EQ(shm_files_in_use(::getpid()).count(mapped), 0u);
  (void)remove_unused_shm_files({mapped}, ::getpid());
  EXPECT_FALSE(fs::exists(mapped));
  ::munmap(p, 1);
  ::close(fd);
}

}  // namespace
}  // namespace argus::launch
