#include "coupling/lammps_export.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "coupling/output_folder.hpp"
#include "particle/durable_file.hpp"
#include "particle/initial_state.hpp"
#include "particle/potential.hpp"
#include "particle/shear_run.hpp"
#include "particle/simulation.hpp"

namespace rheoband::coupling {

namespace {

long long stepsFor(double strain, double rate, double dt) {  // as particle/shear_run.cpp counts
  return static_cast<long long>(std::llround(strain / (rate * dt)));
}

// The three pairs of sizes: LAMMPS types 1 (small) and 2 (large).
struct SizePair {
  int typeI, typeJ;
  std::string name;
  double diameter;
};

std::vector<SizePair> sizePairs(double sizeRatio) {
  return {{1, 1, "D_0_0", 1.0}, {1, 2, "D_0_1", 0.5 * (1.0 + sizeRatio)}, {2, 2, "D_1_1", sizeRatio}};
}

// shortest text that reads back to the same double
std::string num(double v) { return fmt::format("{}", v); }

std::string tableText(const std::vector<PotentialTable>& tables, double u) {
  std::string out = fmt::format(
      "# rheoband: eq. (1) of Irani, Chaudhuri, Heussinger with u = {}, epsilon = 1; x = r / d_ij\n"
      "#   V = (1 - x)^2 - 2 u^2 (x < 1 + u), V = -(1 + 2u - x)^2 (1 + u <= x < 1 + 2u)\n"
      "# {} points uniform in r^2 per section; columns: index r V F = -dV/dr\n\n",
      num(u), kTablePoints);
  for (const auto& t : tables) {
    out += fmt::format("{}\nN {} RSQ {} {}\n\n", t.name, t.r.size(), num(t.inner), num(t.cutoff));
    for (std::size_t i = 0; i < t.r.size(); ++i) {
      out += fmt::format("{} {} {} {}\n", i + 1, num(t.r[i]), num(t.energy[i]), num(t.force[i]));
    }
    out += "\n";
  }
  return out;
}

std::string dataText(const LammpsExport& plan, const particle::ParticleState& s) {
  const auto& sys = plan.band.particles.system;
  std::string out = fmt::format(
      "rheoband initial state: N = {}, phi = {}, seed = {}, relaxed, affine velocities at rate {}\n\n"
      "{} atoms\n2 atom types\n\n0 {} xlo xhi\n0 {} ylo yhi\n-0.5 0.5 zlo zhi\n0 0 0 xy xz yz\n\n"
      "Atoms # sphere\n\n",
      sys.n, num(sys.phi), sys.seed, num(plan.stages.front().rate), sys.n, num(plan.length),
      num(plan.length));
  // atom-ID atom-type diameter density x y z; masses are set to 1 in the input
  for (std::size_t i = 0; i < s.size(); ++i) {
    out += fmt::format("{} {} {} 1 {} {} 0\n", s.id[i] + 1, s.species[i] + 1, num(s.diameter[i]), num(s.x[i]),
                       num(s.y[i]));
  }
  out += "\nVelocities\n\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    out += fmt::format("{} {} {} 0 0 0 0\n", s.id[i] + 1, num(s.vx[i]), num(s.vy[i]));
  }
  return out;
}

std::string inputText(const LammpsExport& plan) {
  const auto& ps = plan.band.particles;
  const auto& sys = ps.system;
  const double area = plan.length * plan.length;
  const double n = static_cast<double>(sys.n);
  std::string in = fmt::format(
      "# rheoband export: the engine's model and protocol for stock LAMMPS.\n"
      "# Runs as `lmp -in {}` or `mpirun -n K lmp -in {}` in this folder; read back with\n"
      "# `rheoband import lammps DIR --out OUT`.\n"
      "# N = {}, phi = {}, u = {}, b = {}, size ratio = {}, seed = {}, dt = {}\n\n",
      kLammpsInput, kLammpsInput, sys.n, num(sys.phi), num(sys.u), num(sys.damping), num(sys.sizeRatio),
      sys.seed, num(ps.integrator.dt));
  in += "units lj\ndimension 2\natom_style sphere\nboundary p p p\ncomm_modify vel yes\n";
  in += fmt::format("read_data {}\nset group all mass 1.0\n", kLammpsData);
  in += fmt::format("neighbor {} bin\nneigh_modify delay 0 every 1 check yes\n\n", num(ps.integrator.skin));
  in += "# eq. (1) tabulated; eq. (2): normal damping b on overlapping pairs only (kn = 0)\n";
  const bool damped = sys.damping > 0;
  in += damped ? fmt::format("pair_style hybrid/overlay table linear {} granular\n", kTablePoints)
               : fmt::format("pair_style table linear {}\n", kTablePoints);
  for (const auto& p : sizePairs(sys.sizeRatio)) {
    in += fmt::format("pair_coeff {} {} {}{} {}\n", p.typeI, p.typeJ, damped ? "table " : "", kLammpsTable, p.name);
  }
  if (damped) {
    in += fmt::format(
        "pair_coeff * * granular hooke 0.0 {} tangential linear_nohistory 0.0 0.0 damping velocity\n",
        num(sys.damping));
  }
  in += fmt::format("fix integrate all nve\nfix planar all enforce2d\ntimestep {}\n\n", num(ps.integrator.dt));
  in += fmt::format(
      "# observables with the engine's conventions (docs/model.md): stresses resist the flow,\n"
      "# pressure is compressive positive, the kinetic part uses the peculiar velocity\n"
      "# c = v - rate (y - L/2) x (the affine start has zero mean velocity), contacts z = 2 pairs / N\n"
      "variable gdot equal {}\n"
      "variable cx atom vx-v_gdot*(y-{})\n"
      "variable kxx atom v_cx*v_cx\nvariable kxy atom v_cx*vy\nvariable kyy atom vy*vy\n"
      "compute kinetic all reduce sum v_kxx v_kxy v_kyy\n"
      "compute virial all pressure NULL virial\n"
      "compute pe all pe\n"
      "# pair counts as sum / mean of the pair distances: all pairs inside d_ij (1 + 2u), and overlaps\n"
      "compute pairs all pair/local dist\ncompute overlaps all pair/local dist cutoff radius\n"
      "compute pairsum all reduce sum c_pairs\ncompute pairmean all reduce ave c_pairs\n"
      "compute overlapsum all reduce sum c_overlaps\ncompute overlapmean all reduce ave c_overlaps\n"
      "variable stress_xy equal -c_virial[4]-c_kinetic[2]/{area}\n"
      "variable stress_xy_virial equal -c_virial[4]\n"
      "variable stress_xx equal -c_virial[1]-c_kinetic[1]/{area}\n"
      "variable stress_yy equal -c_virial[2]-c_kinetic[3]/{area}\n"
      "variable pressure equal 0.5*(c_virial[1]+c_virial[2]+(c_kinetic[1]+c_kinetic[3])/{area})\n"
      "variable pressure_virial equal 0.5*(c_virial[1]+c_virial[2])\n"
      "variable energy_per_particle equal c_pe/{n}\n"
      "variable z equal 2*round(c_pairsum/(c_pairmean+1e-300))/{n}\n"
      "variable z_rep equal 2*round(c_overlapsum/(c_overlapmean+1e-300))/{n}\n"
      "variable z_att equal v_z-v_z_rep\n"
      "variable granular_temperature equal 0.5*(c_kinetic[1]+c_kinetic[3])/{n}\n\n",
      num(plan.stages.front().rate), num(0.5 * plan.length), fmt::arg("area", num(area)), fmt::arg("n", num(n)));
  const std::string series =
      "v_stress_xy v_stress_xy_virial v_stress_xx v_stress_yy v_pressure v_pressure_virial "
      "v_energy_per_particle v_z v_z_rep v_z_att v_granular_temperature";
  for (std::size_t k = 0; k < plan.stages.size(); ++k) {
    const auto& st = plan.stages[k];
    const long long total = st.transientSteps + st.measureSteps;
    in += fmt::format("# stage {}: rate {}, transient strain {} ({} steps), measurement strain {} ({} steps)\n", k,
                      num(st.rate), num(st.transientStrain), st.transientSteps, num(st.measureStrain),
                      st.measureSteps);
    // steps count from the stage start, as the engine samples them
    if (k > 0) in += "reset_timestep 0\n";
    in += fmt::format("variable gdot equal {}\n", num(st.rate));
    in += fmt::format("fix shear all deform 1 xy erate {} remap v flip yes\n", num(st.rate));
    in += fmt::format("fix series all ave/time {} 1 {} {} file {} format \" %.17g\"\n", st.sampleEvery,
                      st.sampleEvery, series, st.seriesFile);
    in += fmt::format("variable stage_strain equal step*dt*v_gdot\n"
                      "thermo_style custom step v_stage_strain v_stress_xy v_pressure v_energy_per_particle v_z cpu\n"
                      "thermo_modify norm no flush yes\nthermo {}\n",
                      std::max(1LL, total / 20));
    if (st.transientSteps > 0) in += fmt::format("run {}\n", st.transientSteps);
    in += fmt::format("dump frames all custom {} {} id type x y vx vy radius ix iy\n", st.dumpEvery, st.dumpFile);
    in += "dump_modify frames sort id format float %.17g\n";
    in += fmt::format("run {}\n", st.measureSteps);
    in += "undump frames\nunfix series\nunfix shear\n\n";
  }
  return in;
}

double finiteOrThrow(const Json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number()) {
    throw std::invalid_argument(fmt::format("{}: key {} is missing or not a number", where, key));
  }
  return j[key].get<double>();
}

}  // namespace

PotentialTable potentialTable(const std::string& name, double diameter, double u, int points) {
  PotentialTable t;
  t.name = name;
  t.diameter = diameter;
  t.inner = kTableInnerFraction * diameter;
  const particle::SoftAttraction model{u};  // u = 0 is the harmonic repulsion
  t.cutoff = model.cutoff() * diameter;
  const double lo2 = t.inner * t.inner, hi2 = t.cutoff * t.cutoff;
  for (int i = 0; i < points; ++i) {
    // the node LAMMPS computes for an RSQ section (and for its internal linear table)
    const double r = i + 1 == points ? t.cutoff : std::sqrt(lo2 + (hi2 - lo2) * i / (points - 1));
    const double x = r / diameter;
    t.r.push_back(r);
    const bool inside = i + 1 < points;  // V and F vanish at the cutoff
    t.energy.push_back(inside ? model.energy(x) : 0.0);
    t.force.push_back(inside ? model.force(x, 1.0 / diameter) : 0.0);
  }
  return t;
}

std::vector<PotentialTable> readPotentialTables(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(fmt::format("table file '{}' is missing or unreadable", path));
  std::vector<PotentialTable> tables;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    PotentialTable t;
    t.name = line;
    std::string header;
    std::getline(in, header);
    std::istringstream h(header);
    std::string nKey, rsq;
    std::size_t count = 0;
    h >> nKey >> count >> rsq >> t.inner >> t.cutoff;
    if (!h || nKey != "N" || rsq != "RSQ") {
      throw std::invalid_argument(fmt::format("table file '{}': section {} has header '{}'", path, t.name, header));
    }
    for (std::size_t i = 0; i < count;) {
      if (!std::getline(in, line)) {
        throw std::invalid_argument(fmt::format("table file '{}': section {} ends after {} of {} rows", path,
                                                t.name, i, count));
      }
      if (line.empty()) continue;
      std::istringstream row(line);
      std::size_t index = 0;
      double r = 0, e = 0, f = 0;
      row >> index >> r >> e >> f;
      if (!row || index != i + 1) {
        throw std::invalid_argument(fmt::format("table file '{}': section {} row '{}'", path, t.name, line));
      }
      t.r.push_back(r);
      t.energy.push_back(e);
      t.force.push_back(f);
      ++i;
    }
    tables.push_back(std::move(t));
  }
  return tables;
}

LammpsExport planLammpsExport(const Scene& scene) {
  LammpsExport plan;
  plan.band = readBandScene(scene);
  const auto& b = plan.band;
  const auto& ps = b.particles;
  if (b.seeds > 1) {
    throw std::invalid_argument(fmt::format(
        "scene key band.seeds = {}: an export is one run; export each seed with --set system.seed=S", b.seeds));
  }
  if (!b.ramp && b.rates.size() > 1) {
    throw std::invalid_argument(fmt::format(
        "scene key {} holds {} rates: an export is one run at one rate (or a ramp through ramp.rates); "
        "export each rate with --set shear.rate=R",
        scene.has("band.rates") ? "band.rates" : "shear.rates", b.rates.size()));
  }
  if (scene.has("surface.phis")) {
    throw std::invalid_argument(
        "scene key surface.phis: an export is one run at system.phi; export each with --set system.phi=PHI");
  }
  if (const auto seeds = scene.integer("flowcurve.seeds", 1, closed(1, 100)); seeds > 1) {
    throw std::invalid_argument(fmt::format(
        "scene key flowcurve.seeds = {}: an export is one run; export each seed with --set system.seed=S", seeds));
  }
  for (const char* key : {"observables.structure_factor", "observables.non_affine"}) {
    if (scene.boolean(key, false)) {
      throw std::invalid_argument(fmt::format(
          "scene key {} = true: the export has no such LAMMPS output; run `rheoband analyze` on its dumps", key));
    }
  }
  plan.sceneText = scene.toToml();
  plan.length = particle::boxLength(ps.system);
  const long long dumpEveryKey = scene.integer("lammps.dump_every", 0, closed(0, 1e12));
  for (std::size_t k = 0; k < b.rates.size(); ++k) {
    LammpsStage st;
    st.rate = b.rates[k];
    st.transientStrain = ps.transientStrain;
    st.measureStrain = ps.measureStrain;
    st.transientSteps = stepsFor(st.transientStrain, st.rate, ps.integrator.dt);
    st.measureSteps = std::max(1LL, stepsFor(st.measureStrain, st.rate, ps.integrator.dt));
    if (static_cast<double>(st.transientSteps + st.measureSteps) * static_cast<double>(ps.system.n) > 1e15) {
      throw std::invalid_argument(fmt::format("scene: stage {} at rate {} has {} steps of {} particles, beyond 1e15 particle-steps",
                                              k, st.rate, st.transientSteps + st.measureSteps, ps.system.n));
    }
    // the engine's sampling interval: shear.sample_every, or about 2000 samples per window
    st.sampleEvery = ps.sampleEvery > 0 ? ps.sampleEvery : std::max(1LL, st.measureSteps / 2000);
    if (st.measureSteps / st.sampleEvery < ps.blocks) {
      throw std::invalid_argument(fmt::format(
          "scene: stage {} samples {} times in its measurement window, fewer than shear.blocks = {}", k,
          st.measureSteps / st.sampleEvery, ps.blocks));
    }
    // frames: lammps.dump_every, or a multiple of the sampling interval giving about 200 frames
    st.dumpEvery = dumpEveryKey > 0 ? dumpEveryKey
                                    : st.sampleEvery * std::max(1LL, st.measureSteps / st.sampleEvery / 200);
    st.seriesFile = fmt::format("series_{:02d}.dat", k);
    st.dumpFile = fmt::format("frames_{:02d}.lammpstrj", k);
    plan.stages.push_back(st);
  }
  return plan;
}

Json lammpsExportJson(const LammpsExport& plan) {
  Json j;
  j["format"] = "rheoband lammps export";
  j["version"] = 1;
  j["n"] = plan.band.particles.system.n;
  j["length"] = plan.length;
  j["dt"] = plan.band.particles.integrator.dt;
  j["ramp"] = plan.band.ramp;
  Json stages = Json::array();
  for (const auto& st : plan.stages) {
    stages.push_back({{"rate", st.rate},
                      {"transient_strain", st.transientStrain},
                      {"measure_strain", st.measureStrain},
                      {"transient_steps", st.transientSteps},
                      {"measure_steps", st.measureSteps},
                      {"sample_every", st.sampleEvery},
                      {"dump_every", st.dumpEvery},
                      {"series_file", st.seriesFile},
                      {"dump_file", st.dumpFile}});
  }
  j["stages"] = stages;
  j["files"] = {kLammpsInput, kLammpsData, kLammpsTable};
  j["scene"] = plan.sceneText;
  return j;
}

LammpsExport lammpsExportFromJson(const Json& j, const std::string& where) {
  if (!j.contains("format") || j["format"] != "rheoband lammps export" || !j.contains("scene") ||
      !j["scene"].is_string() || !j.contains("stages") || !j["stages"].is_array()) {
    throw std::invalid_argument(fmt::format("{} is not a rheoband LAMMPS export description", where));
  }
  // the plan is made again from the stored scene; the stored stages must be the ones it gives
  const Scene scene = Scene::fromString(j["scene"].get<std::string>(), where);
  LammpsExport plan = planLammpsExport(scene);
  if (plan.stages.size() != j["stages"].size()) {
    throw std::invalid_argument(fmt::format("{}: {} stages where its scene gives {}", where, j["stages"].size(),
                                            plan.stages.size()));
  }
  for (std::size_t k = 0; k < plan.stages.size(); ++k) {
    const auto& s = j["stages"][k];
    const auto& st = plan.stages[k];
    if (finiteOrThrow(s, "transient_steps", where) != static_cast<double>(st.transientSteps) ||
        finiteOrThrow(s, "measure_steps", where) != static_cast<double>(st.measureSteps) ||
        finiteOrThrow(s, "sample_every", where) != static_cast<double>(st.sampleEvery)) {
      throw std::invalid_argument(fmt::format("{}: stage {} does not match its scene", where, k));
    }
  }
  return plan;
}

void writeLammpsExport(const Scene& scene, const std::string& dir, const std::vector<std::string>& inputs) {
  const LammpsExport plan = planLammpsExport(scene);
  const auto& ps = plan.band.particles;
  OutputFolder folder(dir, {kLammpsTable, kLammpsData, kLammpsInput, kLammpsPlan}, inputs);
  // rheoband's own start: the relaxed random state with the affine profile of the first rate
  particle::Simulation sim(ps.system, ps.integrator, plan.stages.front().rate,
                           particle::relaxedState(ps.system, ps.integrator));
  sim.setAffineVelocities();
  const particle::ParticleState start = particle::byId(sim.state());
  std::vector<PotentialTable> tables;
  for (const auto& p : sizePairs(ps.system.sizeRatio)) {
    tables.push_back(potentialTable(p.name, p.diameter, ps.system.u, kTablePoints));
  }
  particle::writeFileSynced(folder.partial(kLammpsTable), tableText(tables, ps.system.u));
  particle::writeFileSynced(folder.partial(kLammpsData), dataText(plan, start));
  particle::writeFileSynced(folder.partial(kLammpsInput), inputText(plan));
  folder.writeJson(kLammpsPlan, lammpsExportJson(plan));
  folder.commit();
}

}  // namespace rheoband::coupling
