// surface.json: the typed surface written and read back gives the same numbers, and a file that
// breaks the format (axes that do not increase or are too short, tables of the wrong shape,
// non-finite values, negative errors) is a one-line error naming the file and the key.
#include <gtest/gtest.h>

#include <string>

#include "coupling/surface_data.hpp"

namespace rheoband::coupling {
namespace {

Surface sample() {
  Surface s;
  s.phi = {0.64, 0.68, 0.72};
  s.rate = {3e-4, 1e-3};
  s.stressXy = {{1e-4, 2e-4}, {3e-4, 4e-4}, {5e-4, 6e-4}};
  s.stressXySem = {{1e-5, 1e-5}, {2e-5, 2e-5}, {3e-5, 3e-5}};
  s.pressure = {{-1e-4, 2e-4}, {4e-4, 5e-4}, {9e-4, 1.2e-3}};
  s.pressureSem = {{8e-5, 8e-5}, {8e-5, 8e-5}, {8e-5, 8e-5}};
  s.scene = "[system]\nn = 1000\n";
  return s;
}

std::string errorOf(const Json& j) {
  try {
    surfaceFromJson(j, "x/surface.json");
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(SurfaceData, RoundTripGivesTheSameNumbers) {
  const Surface s = sample();
  const Json j = surfaceJson(s);
  EXPECT_EQ(j["pressure"][1][0].get<double>(), 4e-4);  // row phi[1], column rate[0]
  const Surface back = surfaceFromJson(Json::parse(j.dump()), "x");
  EXPECT_EQ(back.phi, s.phi);
  EXPECT_EQ(back.rate, s.rate);
  EXPECT_EQ(back.stressXy, s.stressXy);
  EXPECT_EQ(back.stressXySem, s.stressXySem);
  EXPECT_EQ(back.pressure, s.pressure);
  EXPECT_EQ(back.pressureSem, s.pressureSem);
  EXPECT_EQ(back.scene, s.scene);
}

TEST(SurfaceData, BrokenFilesAreOneLineErrors) {
  Json j = surfaceJson(sample());
  j["phi"] = {0.64, 0.72, 0.68};
  EXPECT_EQ(errorOf(j), "surface 'x/surface.json': key phi must increase (0.68 follows 0.72)");
  j = surfaceJson(sample());
  j["rate"] = {1e-3};
  EXPECT_EQ(errorOf(j), "surface 'x/surface.json': key rate must be a list of at least 2 numbers");
  j = surfaceJson(sample());
  j["stress_xy"][2] = {5e-4};
  EXPECT_EQ(errorOf(j),
            "surface 'x/surface.json': key stress_xy must be a 3 x 2 table of finite numbers (rows phi, columns rate)");
  j = surfaceJson(sample());
  j["pressure"][0][1] = nullptr;
  EXPECT_EQ(errorOf(j), "surface 'x/surface.json': key pressure holds null, allowed: a finite number");
  j = surfaceJson(sample());
  j["pressure_sem"][0][1] = -1.0;
  EXPECT_EQ(errorOf(j), "surface 'x/surface.json': key pressure_sem holds -1.0, allowed: a finite number >= 0");
  EXPECT_THROW(readSurfaceFile("/nonexistent/surface.json"), std::invalid_argument);
}

}  // namespace
}  // namespace rheoband::coupling
