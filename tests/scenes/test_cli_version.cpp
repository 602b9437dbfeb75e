// `stratadem --version`: the build's revision, the Kokkos version and its backend, exit status 0.
#include "../support/scene_helpers.hpp"

#include <gtest/gtest.h>

#include <string>

namespace stratadem {
namespace {

TEST(Cli, VersionNamesTheRevisionTheKokkosVersionAndItsBackend)
{
    testing::TempDir tmp("stratadem-version");
    auto [status, text] = testing::run_stratadem_capture({"--version"}, tmp / "out.txt");
    EXPECT_EQ(status, 0) << text;
    EXPECT_EQ(text.rfind("stratadem ", 0), 0u) << text;
    EXPECT_TRUE(testing::contains(text, ", Kokkos ")) << text;
    EXPECT_TRUE(testing::contains(text, "threads: ")) << text;
    const bool backend =
        testing::contains(text, "(Serial,") || testing::contains(text, "(OpenMP,") || testing::contains(text, "(Cuda,");
    EXPECT_TRUE(backend) << text;
}

}  // namespace
}  // namespace stratadem
