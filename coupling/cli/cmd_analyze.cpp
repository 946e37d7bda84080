// rheoband analyze TRAJ --out DIR: rheoband's observables on an existing LAMMPS dump or GSD file (S(q) and
// partials, y-profiles, band analysis, non-affine dynamics when the dump can be unwrapped), so
// LAMMPS runs get the same analysis without rerunning anything.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <fmt/format.h>
#include <hdf5.h>

#include "coupling/cli/common.hpp"
#include "coupling/hdf5_output.hpp"
#include "coupling/output_folder.hpp"
#include "coupling/shear_summary.hpp"
#include "coupling/summary.hpp"
#include "particle/observables/band_analysis.hpp"
#include "particle/observables/flow_profiles.hpp"
#include "particle/observables/gsd_reader.hpp"
#include "particle/observables/lammps_dump_reader.hpp"
#include "particle/observables/non_affine_dynamics.hpp"
#include "particle/observables/snapshot_export.hpp"
#include "particle/observables/structure_factor.hpp"

namespace rheoband::cli {

namespace {

using coupling::Json;
using coupling::meanSem;
namespace p = rheoband::particle;

struct AnalyzeOptions {
  std::string trajectory;
  std::string out = "out";
  double rate = std::numeric_limits<double>::quiet_NaN();
  double dt = 0.02;
  int bins = 50;
  double qMax = 10.0;
  double peakQMin = 0.3;
  double peakQMax = 3.0;
  std::size_t every = 1;
  std::string method = "fft";
  std::string gsd;
  double streamZero = std::numeric_limits<double>::quiet_NaN();
  int originEvery = 0;
};

// JSON numbers; NaN (an empty bin, a missing error) becomes null.
Json array(const std::vector<double>& v) {
  Json a = Json::array();
  for (double x : v) a.push_back(std::isfinite(x) ? Json(x) : Json(nullptr));
  return a;
}


// DIR/analyze.h5: the arrays of the summary as datasets, one group per observable, in a
// coupling::Hdf5File (built in memory; written, synced and renamed when it goes out of scope).
class H5Out {
 public:
  explicit H5Out(coupling::Hdf5File& file) : file_(file) {}
  void put(const std::string& group, const std::string& name, const std::vector<double>& v) {
    auto it = groups_.find(group);
    if (it == groups_.end()) it = groups_.emplace(group, file_.group(group)).first;
    coupling::writeDataset(it->second, name, v);
  }

 private:
  coupling::Hdf5File& file_;
  std::map<std::string, hid_t> groups_;
};

// The options' numbers, before any reading: a rate (when given) positive and finite, an ordered
// peak window of finite wave numbers.
void validateOptions(const AnalyzeOptions& o, bool rateGiven) {
  if (rateGiven && !(std::isfinite(o.rate) && o.rate > 0.0)) {
    throw std::invalid_argument(fmt::format(
        "--rate = {} is not allowed: give the imposed shear rate, a positive finite number", o.rate));
  }
  if (!std::isfinite(o.peakQMin) || !std::isfinite(o.peakQMax) || !(o.peakQMin >= 0.0) ||
      !(o.peakQMin < o.peakQMax)) {
    throw std::invalid_argument(fmt::format(
        "--peak-qmin = {} and --peak-qmax = {} are not a window: need 0 <= --peak-qmin < "
        "--peak-qmax, both finite",
        o.peakQMin, o.peakQMax));
  }
  if (!std::isfinite(o.dt) || !std::isfinite(o.qMax) ||
      (!std::isnan(o.streamZero) && !std::isfinite(o.streamZero))) {
    throw std::invalid_argument(fmt::format("--dt = {}, --qmax = {} and --stream-zero = {} must be finite",
                                            o.dt, o.qMax, o.streamZero));
  }
}

int run(const AnalyzeOptions& o) {
  const bool isGsd = o.trajectory.size() >= 4 && o.trajectory.substr(o.trajectory.size() - 4) == ".gsd";
  const auto frames = isGsd ? p::readGsd(o.trajectory, {o.every, 0})
                            : p::readLammpsDump(o.trajectory, {o.every, 0});
  const double length = frames.front().box.length();
  for (const auto& f : frames)
    if (std::abs(f.box.length() - length) > 1e-12 * length || f.state.size() != frames.front().state.size())
      throw std::invalid_argument(fmt::format(
          "analyze trajectory '{}': box or particle count changes at timestep {}; need one system",
          o.trajectory, f.timestep));
  coupling::OutputFolder folder(o.out, {"analyze.h5", "summary.json"}, {o.trajectory, o.gsd});

  p::StructureFactorOptions sfo;
  sfo.qMax = o.qMax;
  sfo.peakQMin = o.peakQMin;
  sfo.peakQMax = o.peakQMax;
  sfo.method = o.method == "direct" ? p::StructureFactorMethod::kDirect : p::StructureFactorMethod::kFft;
  p::StructureFactor sf(sfo);
  const bool haveRate = std::isfinite(o.rate);
  p::FlowProfileOptions po;
  po.bins = o.bins;
  po.rate = haveRate ? o.rate : 0.0;
  po.windowStrain = std::numeric_limits<double>::max();  // one profile per frame
  p::FlowProfiles profiles(po);
  p::NonAffineOptions nao;
  nao.rate = po.rate;
  nao.originEvery = o.originEvery;
  // Where the streaming velocity vanishes: LAMMPS at ylo (0 after the reader's shift), rheoband
  // and its GSD files at L/2.
  nao.streamingZeroY = std::isfinite(o.streamZero) ? o.streamZero : (isGsd ? 0.5 * length : 0.0);
  p::NonAffineDynamics dynamics(nao);
  const bool canUnwrap = frames.size() >= 3 && frames.front().unwrapped && haveRate;
  std::unique_ptr<p::GsdWriter> gsd;
  if (!o.gsd.empty()) gsd = std::make_unique<p::GsdWriter>(o.gsd);

  for (const auto& f : frames) {
    const double time = static_cast<double>(f.timestep) * o.dt;
    sf.sample(f.state, f.box, time);
    profiles.sample(f.state, f.box, time);
    profiles.closeWindow();
    if (canUnwrap) dynamics.sample(f.state, f.box, time);
    if (gsd) gsd->append(f.state, f.box, static_cast<std::uint64_t>(f.timestep));
  }
  if (gsd) gsd->close();

  Json summary;
  summary["command"] = "analyze";
  summary["trajectory"] = o.trajectory;
  summary["frames"] = frames.size();
  summary["n"] = frames.front().state.size();
  summary["length"] = length;
  summary["timesteps"] = Json::array();
  for (const auto& f : frames) summary["timesteps"].push_back(f.timestep);
  summary["rate"] = haveRate ? Json(o.rate) : Json(nullptr);

  const auto s = sf.result();
  Json js;
  js["method"] = o.method;
  js["q_max"] = o.qMax;
  js["grid"] = {s.gridX, s.gridY};
  js["frames"] = s.samples;
  js["q"] = array(s.q);
  js["S"] = array(s.S);
  js["S_sem"] = array(s.SSem);
  js["S00"] = array(s.S00);
  js["S11"] = array(s.S11);
  js["S01"] = array(s.S01);
  js["peak_window"] = {o.peakQMin, o.peakQMax};
  js["peak_q"] = s.peakQ;
  js["peak_S"] = s.peakS;
  js["peak_S_sem"] = std::isfinite(s.peakSSem) ? Json(s.peakSSem) : Json(nullptr);
  js["bin_width"] = s.binWidth;
  summary["structure_factor"] = js;

  const auto pr = profiles.result();
  Json jp;
  jp["bins"] = o.bins;
  jp["y"] = array(pr.y);
  jp["vx"] = array(pr.vx);
  jp["vx_sem"] = array(pr.vxSem);
  jp["density"] = array(pr.density);
  jp["density_sem"] = array(pr.densitySem);
  jp["area_fraction"] = array(pr.areaFraction);
  jp["area_fraction_sem"] = array(pr.areaFractionSem);
  if (haveRate) {
    jp["local_rate"] = array(pr.localRate);
    jp["local_rate_sem"] = array(pr.localRateSem);
  }
  summary["profiles"] = jp;

  p::BandResult br;
  if (haveRate) {
    p::BandAnalysis bands;
    bands.addWindows(pr, length);
    br = bands.result();
    Json jb = coupling::bandFitJson(br.centredFit);
    jb["banded_fraction"] = br.bandedFraction;
    jb["centred_y"] = array(br.centredY);
    jb["centred_local_rate"] = array(br.centredRate);
    jb["band_centre"] = {{"time", array(br.time)}, {"centre", array(br.centre)},
                         {"sem", array(br.centreSem)}};
    summary["bands"] = jb;
  } else {
    summary["bands"] = "skipped: give --rate (the imposed shear rate) for local-rate profiles and bands";
  }
  const auto d = dynamics.result();
  if (canUnwrap) {
    Json jd;
    jd["streaming_zero_y"] = nao.streamingZeroY;
    jd["lag"] = array(d.lag);
    jd["msd_x"] = array(d.msdX);
    jd["msd_y"] = array(d.msdY);
    jd["origins"] = array(d.origins);
    jd["mean_square_vx"] = meanSem(d.meanSquareVx.mean, d.meanSquareVx.sem);
    jd["mean_square_vy"] = meanSem(d.meanSquareVy.mean, d.meanSquareVy.sem);
    jd["diffusion_x"] = meanSem(d.diffusionX.mean, d.diffusionX.sem);
    jd["diffusion_y"] = meanSem(d.diffusionY.mean, d.diffusionY.sem);
    summary["non_affine"] = jd;
  } else {
    summary["non_affine"] =
        "skipped: needs --rate, at least 3 frames and unwrappable positions (ix iy or xu yu columns)";
  }
  try {  // a failed write says where the partial output is
    {
      coupling::Hdf5File file(folder.partial("analyze.h5"));
      H5Out h5(file);
      h5.put("structure_factor", "q", s.q);
      h5.put("structure_factor", "S", s.S);
      h5.put("structure_factor", "S_sem", s.SSem);
      h5.put("structure_factor", "S00", s.S00);
      h5.put("structure_factor", "S11", s.S11);
      h5.put("structure_factor", "S01", s.S01);
      h5.put("profiles", "y", pr.y);
      h5.put("profiles", "vx", pr.vx);
      h5.put("profiles", "vx_sem", pr.vxSem);
      h5.put("profiles", "density", pr.density);
      h5.put("profiles", "area_fraction", pr.areaFraction);
      if (haveRate) {
        h5.put("profiles", "local_rate", pr.localRate);
        h5.put("profiles", "local_rate_sem", pr.localRateSem);
        h5.put("bands", "time", br.time);
        h5.put("bands", "centre", br.centre);
        h5.put("bands", "centre_sem", br.centreSem);
        h5.put("bands", "centred_y", br.centredY);
        h5.put("bands", "centred_local_rate", br.centredRate);
      }
      if (canUnwrap) {
        h5.put("non_affine", "lag", d.lag);
        h5.put("non_affine", "msd_x", d.msdX);
        h5.put("non_affine", "msd_y", d.msdY);
        h5.put("non_affine", "origins", d.origins);
      }
    }  // analyze.h5 written
    summary["files"] = {"analyze.h5"};
    folder.writeJson("summary.json", summary);
    folder.commit();
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(fmt::format("{}; {}", e.what(), folder.partialNote()));
  }
  std::printf("analyze: %zu frame(s), N = %zu, L = %.6g; S* = %.4g at q* = %.4g; summary in %s/summary.json\n",
              frames.size(), frames.front().state.size(), length, s.peakS, s.peakQ, o.out.c_str());
  return 0;
}

}  // namespace

void registerAnalyze(CLI::App& app) {
  auto o = std::make_shared<AnalyzeOptions>();
  auto* cmd = app.add_subcommand(
      "analyze", "S(q), profiles, bands and non-affine dynamics of a LAMMPS dump (docs/observables.md)");
  cmd->add_option("trajectory", o->trajectory,
                  "LAMMPS text dump (columns id type x y [vx vy] radius|diameter; type 1 small, 2 large) or a .gsd file (HOOMD schema)")
      ->required();
  cmd->add_option("--out", o->out, "output directory")->capture_default_str();
  auto* rate = cmd->add_option("--rate", o->rate, "imposed shear rate (needed for local rates, bands, dynamics)");
  cmd->add_option("--dt", o->dt, "time per LAMMPS timestep")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--bins", o->bins, "profile bins along y")->capture_default_str()->check(CLI::Range(3, 100000));
  cmd->add_option("--qmax", o->qMax, "largest |q| of S(q)")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--peak-qmin", o->peakQMin, "low-q peak window, lower end")->capture_default_str();
  cmd->add_option("--peak-qmax", o->peakQMax, "low-q peak window, upper end")->capture_default_str();
  cmd->add_option("--every", o->every, "use every n-th frame")->capture_default_str()->check(CLI::PositiveNumber);
  cmd->add_option("--method", o->method, "S(q) method")
      ->capture_default_str()
      ->check(CLI::IsMember({"fft", "direct"}));
  cmd->add_option("--gsd", o->gsd, "also write the frames as a GSD file for viewers");
  cmd->add_option("--origin-every", o->originEvery,
                  "MSD: a new time origin every this many frames (0: the first frame only)")
      ->capture_default_str()
      ->check(CLI::NonNegativeNumber);
  cmd->add_option("--stream-zero", o->streamZero,
                  "y (from the cell bottom) where the streaming velocity vanishes; default 0 for "
                  "LAMMPS dumps (vx = rate (y - ylo)), L/2 for GSD (rheoband's convention)");
  cmd->callback([o, rate] {
    validateOptions(*o, rate->count() > 0);
    const int status = run(*o);
    if (status != 0) throw CLI::RuntimeError(status);
  });
}

}  // namespace rheoband::cli
