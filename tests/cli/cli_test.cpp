// The prism command as a user runs it: output on stdout, errors on stderr, exit statuses.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <regex>
#include <string>
#include <fstream>
#include <sstream>
#include <sys/wait.h>

#include "../spectrum/test_support.h"

#include <filesystem>
#include <iterator>

namespace {

struct Result {
  int status;
  std::string out, err;
};

Result run(const std::string& arguments) {
  prism::testing::TemporaryFile err_file("stderr", "");
  const std::string command = std::string(PRISM_BINARY) + " " + arguments + " 2>" + err_file.path().string();
  FILE* pipe = popen(command.c_str(), "r");
  std::string out;
  std::array<char, 4096> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  const int status = pclose(pipe);
  std::ifstream in(err_file.path());
  std::string err((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, err};
}

std::vector<double> json_array(const std::string& json, const std::string& key) {
  const std::regex pattern("\"" + key + "\": \\[([^\\]]*)\\]");
  std::smatch m;
  if (!std::regex_search(json, m, pattern)) return {};
  std::vector<double> values;
  std::stringstream s(m[1].str());
  for (std::string item; std::getline(s, item, ',');) values.push_back(std::stod(item));
  return values;
}

TEST(Cli, ColorOfD65) {
  const Result r = run("color stdillum-D65");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto xyz = json_array(r.out, "XYZ"), xy = json_array(r.out, "xy");
  const auto rgb = json_array(r.out, "linear_srgb"), rgb8 = json_array(r.out, "srgb8");
  ASSERT_EQ(xyz.size(), 3u) << r.out;
  ASSERT_EQ(xy.size(), 2u);
  ASSERT_EQ(rgb.size(), 3u);
  ASSERT_EQ(rgb8.size(), 3u);
  EXPECT_NEAR(xyz[1], 1.0, 1e-6);
  EXPECT_NEAR(xy[0], 0.3127, 5e-4);
  EXPECT_NEAR(rgb[0], 1.0, 2e-3);
  EXPECT_EQ(rgb8[0], 255);
}

TEST(Cli, ColorOfAReflectanceUnderSodium) {
  // A perfect white under any illuminant has Y = 1; under low-pressure sodium it is orange.
  const Result r = run("color stdillum-E --as reflectance --under lamp-sodium-lp");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto xyz = json_array(r.out, "XYZ"), xy = json_array(r.out, "xy");
  EXPECT_NEAR(xyz[1], 1.0, 1e-5);
  EXPECT_NEAR(xy[0], 0.57, 0.01);
}

TEST(Cli, ColorOfBlackbodyAndFile) {
  EXPECT_EQ(run("color blackbody:2856").status, 0);
  const prism::testing::TemporaryFile csv("flat.csv", "nm,value\n360,1\n830,1\n");
  const Result r = run("color " + csv.path().string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NEAR(json_array(r.out, "xy")[0], 1.0 / 3.0, 5e-4);
}

TEST(Cli, ErrorsAreOneLineWithStatusTwo) {
  const Result unknown = run("color stdillum-Q7");
  EXPECT_EQ(unknown.status, 2);
  EXPECT_TRUE(unknown.out.empty());
  EXPECT_NE(unknown.err.find("stdillum-Q7"), std::string::npos);
  EXPECT_EQ(std::count(unknown.err.begin(), unknown.err.end(), '\n'), 1) << unknown.err;

  const prism::testing::TemporaryFile bad("bad.sp", "SPECT\nBEGIN_DATA\n0.1 x\nEND_DATA\n");
  const Result malformed = run("color " + bad.path().string());
  EXPECT_EQ(malformed.status, 2);
  EXPECT_NE(malformed.err.find(bad.path().string() + ":"), std::string::npos) << malformed.err;

  EXPECT_EQ(run("color").status, 2);
  EXPECT_EQ(run("color stdillum-A --as paint").status, 2);
  EXPECT_EQ(run("--wavelength-range 900 300 color stdillum-A").status, 2);
}

TEST(Cli, RenderWritesTheImageAndStats) {
  const prism::testing::TemporaryFile scratch("unused", "");
  const auto png = scratch.folder() / "box.png", stats = scratch.folder() / "stats.json";
  const std::string scene = std::string(PRISM_TEST_DATA_DIR) + "/cornell-box-32.pbrt";
  const Result r = run("render " + scene + " -o " + png.string() + " --spp 2 --threads 2 --mode rgb --stats " +
                       stats.string() + " --quiet");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(r.err.empty()) << r.err;
  EXPECT_GT(std::filesystem::file_size(png), 100u);
  std::ifstream in(stats);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (const char* key : {"\"integrator\": \"path\"", "\"mode\": \"rgb\"", "\"resolution\": [32, 32]",
                          "\"samples_per_pixel\": 2", "\"rays\"", "\"wall_seconds\"", "\"peak_memory_bytes\""})
    EXPECT_NE(json.find(key), std::string::npos) << key << " in " << json;
}

TEST(Cli, RenderStopsAtItsTimeBudget) {
  const prism::testing::TemporaryFile scratch("unused", "");
  const auto exr = scratch.folder() / "box.exr", stats = scratch.folder() / "stats.json";
  const std::string scene = std::string(PRISM_TEST_DATA_DIR) + "/cornell-box-32.pbrt";
  // A million passes would take hours; the budget stops it after about a second.
  const Result r = run("render " + scene + " -o " + exr.string() + " --spp 1000000 --time 0.5 --stats " + stats.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_TRUE(std::filesystem::exists(exr));
  std::ifstream in(stats);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"stopped_early\": true"), std::string::npos) << json;
}

TEST(Cli, RenderWritesTheImageSoFarOnCtrlC) {
  const prism::testing::TemporaryFile scratch("unused", "");
  const auto exr = scratch.folder() / "box.exr", stats = scratch.folder() / "stats.json";
  const std::string scene = std::string(PRISM_TEST_DATA_DIR) + "/cornell-box-32.pbrt";
  // Start a render of a million passes, interrupt it after a second, and wait for it.
  const std::string script = std::string(PRISM_BINARY) + " render " + scene + " -o " + exr.string() +
                             " --spp 1000000 --quiet --stats " + stats.string() +
                             " & pid=$!; sleep 1; kill -INT $pid; wait $pid; echo status=$?";
  FILE* pipe = popen(("sh -c '" + script + "'").c_str(), "r");
  std::string out;
  std::array<char, 256> buffer{};
  while (std::size_t n = fread(buffer.data(), 1, buffer.size(), pipe)) out.append(buffer.data(), n);
  pclose(pipe);
  EXPECT_NE(out.find("status=0"), std::string::npos) << out;
  EXPECT_TRUE(std::filesystem::exists(exr));
  std::ifstream in(stats);
  const std::string json((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(json.find("\"stopped_early\": true"), std::string::npos) << json;
}

TEST(Cli, RenderErrorsNameTheFileAndWriteNothing) {
  const prism::testing::TemporaryFile bad("bad.pbrt", "Camera \"perspective\"\nWorldBegin\nShape \"cube\"\n");
  const auto out = bad.folder() / "out.png";
  const Result r = run("render " + bad.path().string() + " -o " + out.string());
  EXPECT_EQ(r.status, 2);
  EXPECT_NE(r.err.find(bad.path().string() + ":3:1: unsupported shape \"cube\""), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(out));
  EXPECT_EQ(run("render /nonexistent/scene.pbrt").status, 2);
  EXPECT_EQ(run("render " + bad.path().string() + " -o x.tiff").status, 2);
}

TEST(Cli, DemoWritesAnImage) {
  const prism::testing::TemporaryFile scratch("unused", "");
  const auto png = scratch.folder() / "demo.png";
  const Result r = run("demo -o " + png.string());
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_GT(std::filesystem::file_size(png), 1000u);
  EXPECT_NE(r.out.find("lamp-sodium-lp"), std::string::npos);
}

}  // namespace
