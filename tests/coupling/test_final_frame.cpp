// The final frame of a run (coupling/final_frame.hpp): contact numbers with and without rattlers
// on configurations counted by hand, across the Lees-Edwards boundary, and on a run's own file
// against the engine's contact count at the same step.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "coupling/final_frame.hpp"
#include "coupling/paper_campaign.hpp"
#include "particle/h5md_writer.hpp"
#include "particle/system_params.hpp"

namespace rc = rheoband::coupling;
namespace fs = std::filesystem;

namespace {

// m x m unit disks on a square lattice of spacing 1 in a box of side m: every disk touches four.
rc::FinalFrame squareLattice(int m) {
  rc::FinalFrame f;
  f.length = m;
  for (int i = 0; i < m; ++i) {
    for (int j = 0; j < m; ++j) {
      f.x.push_back(0.5 + i);
      f.y.push_back(0.5 + j);
      f.diameter.push_back(1.0);
    }
  }
  return f;
}

}  // namespace

TEST(FinalFrame, SquareLatticeHasFourContactsAndNoRattlers) {
  for (const double u : {0.0, 2e-4, 0.05}) {
    const rc::ContactNumbers c = rc::contactNumbers(squareLattice(4), u);
    EXPECT_EQ(c.z, 4.0) << u;
    EXPECT_EQ(c.zNoRattlers, 4.0) << u;
    EXPECT_EQ(c.rattlers, 0) << u;
  }
}

TEST(FinalFrame, ASmallDiskInTheLatticeIsARattler) {
  rc::FinalFrame f = squareLattice(4);
  f.diameter[0] = 0.5;  // d_ij = 0.75 < 1 to each of its four lattice neighbours
  const rc::ContactNumbers c = rc::contactNumbers(f, 0.0);
  EXPECT_EQ(c.rattlers, 1);
  EXPECT_DOUBLE_EQ(c.z, 2.0 * 28 / 16);            // 32 lattice bonds less its four
  EXPECT_DOUBLE_EQ(c.zNoRattlers, 2.0 * 28 / 15);  // its neighbours keep three each
}

TEST(FinalFrame, AChainIsAllRattlers) {
  rc::FinalFrame f;
  f.length = 10;
  for (int i = 0; i < 4; ++i) {
    f.x.push_back(1.0 + i);
    f.y.push_back(5.0);
    f.diameter.push_back(1.0);
  }
  const rc::ContactNumbers c = rc::contactNumbers(f, 0.0);
  EXPECT_DOUBLE_EQ(c.z, 1.5);
  EXPECT_EQ(c.rattlers, 4);
  EXPECT_EQ(c.zNoRattlers, 0.0);
}

TEST(FinalFrame, ContactsAcrossTheLeesEdwardsBoundaryFollowTheImageShift) {
  rc::FinalFrame f;
  f.length = 10;
  f.x = {1.0, 4.0};
  f.y = {0.2, 9.7};
  f.diameter = {1.0, 1.0};
  f.strain = 0.3;  // the image one period down is shifted by -3 in x: the pair is 0.5 apart
  EXPECT_EQ(rc::contactNumbers(f, 0.0).z, 1.0);
  f.strain = 0.0;
  EXPECT_EQ(rc::contactNumbers(f, 0.0).z, 0.0);
  f.strain = 1.3;  // one more whole period of strain: the same images
  EXPECT_EQ(rc::contactNumbers(f, 0.0).z, 1.0);
}

TEST(FinalFrame, ARunsFileGivesItsBoxItsStrainAndTheEnginesContactCount) {
  const fs::path dir =
      fs::temp_directory_path() / ("rheoband_final_frame_run_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  rc::PaperRunSpec s;
  s.n = 256;
  s.phi = 0.86;
  s.u = 2e-4;
  s.rate = 1e-2;
  s.transientStrain = 0.1;
  s.measureStrain = 0.3;
  s.checks = {"bagnold"};
  rc::CampaignOptions o;
  o.dir = dir.string();
  o.progress = false;
  o.plan = {s};
  rc::runPaperCampaign(o);
  const std::string file = (dir / "runs" / s.key() / "shear.h5").string();
  const rc::FinalFrame f = rc::readFinalFrame(file);
  rheoband::particle::SystemParams system;
  system.n = s.n;
  system.phi = s.phi;
  EXPECT_DOUBLE_EQ(f.length, rheoband::particle::boxLength(system));
  ASSERT_EQ(f.x.size(), 256u);
  for (std::size_t i = 0; i < f.x.size(); ++i) {
    EXPECT_TRUE(f.x[i] >= 0 && f.x[i] < f.length && f.y[i] >= 0 && f.y[i] < f.length);
    EXPECT_TRUE(f.diameter[i] == 1.0 || f.diameter[i] == 1.4);
  }
  // the protocol's whole strain, to within the last step's rate * dt
  EXPECT_NEAR(f.strain, 0.4, s.rate * s.dt);
  // the last sample is the last step: the engine's z then is this frame's contact count
  const auto z = rheoband::particle::readH5mdObservable(file, "z");
  const auto strain = rheoband::particle::readH5mdObservable(file, "strain");
  ASSERT_NEAR(strain.back(), f.strain, 1e-12);
  EXPECT_DOUBLE_EQ(rc::contactNumbers(f, s.u).z, z.back());
  fs::remove_all(dir);
}

TEST(FinalFrame, AFileWithoutAFrameIsNamed) {
  try {
    rc::readFinalFrame("/nonexistent/shear.h5");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/shear.h5"), std::string::npos);
  }
}
