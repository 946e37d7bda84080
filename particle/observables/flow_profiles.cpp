#include "particle/observables/flow_profiles.hpp"

#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace rheoband::particle {

namespace {
constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
}

std::vector<double> localShearRate(const std::vector<double>& vx, double length, double rate) {
  const std::size_t n = vx.size();
  std::vector<double> g(n, kNan);
  if (n < 3) return g;
  const double dy = length / static_cast<double>(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double up = i + 1 < n ? vx[i + 1] : vx[0] + rate * length;
    const double down = i > 0 ? vx[i - 1] : vx[n - 1] - rate * length;
    g[i] = (up - down) / (2.0 * dy);
  }
  return g;
}

FlowProfiles::FlowProfiles(FlowProfileOptions options) : options_(options) {
  if (options_.bins < 3)
    throw std::invalid_argument("profile bins = " + std::to_string(options_.bins) +
                                " is outside the allowed range [3, inf)");
  if (!(options_.windowStrain > 0.0))
    throw std::invalid_argument("profile windowStrain = " + std::to_string(options_.windowStrain) +
                                " is outside the allowed range (0, inf)");
}

void FlowProfiles::sample(const ParticleState& state, const LeesEdwardsBox& box, double time,
                          const ProfileInputs& inputs) {
  const auto bins = static_cast<std::size_t>(options_.bins);
  if (length_ == 0.0) length_ = box.length();
  if (box.length() != length_)
    throw std::invalid_argument("profiles: box length changed between samples (" +
                                std::to_string(length_) + " -> " + std::to_string(box.length()) + ")");
  const std::size_t n = state.size();
  for (const auto* a : {inputs.stressXy, inputs.normalStress, inputs.contacts})
    if (a != nullptr && a->size() != n)
      throw std::invalid_argument("profiles: per-particle input has " + std::to_string(a->size()) +
                                  " entries for " + std::to_string(n) + " particles");
  if (inputs.cavityFraction != nullptr && inputs.cavityFraction->size() != bins)
    throw std::invalid_argument("profiles: cavity input has " + std::to_string(inputs.cavityFraction->size()) +
                                " bins for " + std::to_string(bins));
  if (!open_) {
    for (auto* v : {&count_, &sumVx_, &sumArea_, &sumStress_, &sumNormal_, &sumContacts_, &sumCavity_})
      v->assign(bins, 0.0);
    current_ = ProfileWindow{};
    current_.timeStart = time;
    current_.strainStart = box.strain();
    open_ = true;
  }
  const double scale = static_cast<double>(bins) / length_;
  for (std::size_t j = 0; j < n; ++j) {
    auto b = static_cast<std::size_t>(state.y[j] * scale);
    if (b >= bins) b = bins - 1;  // y == L after rounding
    count_[b] += 1.0;
    sumVx_[b] += state.vx[j];
    sumArea_[b] += 0.25 * std::numbers::pi * state.diameter[j] * state.diameter[j];
    if (inputs.stressXy != nullptr) sumStress_[b] += (*inputs.stressXy)[j];
    if (inputs.normalStress != nullptr) sumNormal_[b] += (*inputs.normalStress)[j];
    if (inputs.contacts != nullptr) sumContacts_[b] += (*inputs.contacts)[j];
  }
  if (inputs.cavityFraction != nullptr) {
    for (std::size_t b = 0; b < bins; ++b) sumCavity_[b] += (*inputs.cavityFraction)[b];
    current_.cavitySamples++;
  }
  hasStress_ = hasStress_ || inputs.stressXy != nullptr;
  hasNormalStress_ = hasNormalStress_ || inputs.normalStress != nullptr;
  hasContacts_ = hasContacts_ || inputs.contacts != nullptr;
  hasCavities_ = hasCavities_ || inputs.cavityFraction != nullptr;
  current_.samples++;
  current_.timeEnd = time;
  current_.strainEnd = box.strain();
  if (std::abs(current_.strainEnd - current_.strainStart) >= options_.windowStrain * (1.0 - 1e-12))
    closeWindow();
}

void FlowProfiles::closeWindow() {
  if (!open_) return;
  open_ = false;
  if (current_.samples == 0) return;
  const std::size_t bins = count_.size();
  const double binArea = length_ * length_ / static_cast<double>(bins);
  const double norm = 1.0 / (static_cast<double>(current_.samples) * binArea);
  ProfileWindow& w = current_;
  for (auto* v : {&w.vx, &w.density, &w.areaFraction, &w.stressXy, &w.normalStress, &w.z, &w.cavityFraction})
    v->assign(bins, kNan);
  for (std::size_t b = 0; b < bins; ++b) {
    w.density[b] = count_[b] * norm;
    w.areaFraction[b] = sumArea_[b] * norm;
    if (hasStress_) w.stressXy[b] = sumStress_[b] * norm;
    if (hasNormalStress_) w.normalStress[b] = sumNormal_[b] * norm;
    if (w.cavitySamples > 0) w.cavityFraction[b] = sumCavity_[b] / static_cast<double>(w.cavitySamples);
    if (count_[b] > 0.0) {
      w.vx[b] = sumVx_[b] / count_[b];
      if (hasContacts_) w.z[b] = sumContacts_[b] / count_[b];
    }
  }
  w.localRate = localShearRate(w.vx, length_, options_.rate);
  windows_.push_back(std::move(current_));
  current_ = ProfileWindow{};
}

FlowProfilesResult FlowProfiles::result() const {
  FlowProfilesResult r;
  const auto bins = static_cast<std::size_t>(options_.bins);
  r.hasStress = hasStress_;
  r.hasNormalStress = hasNormalStress_;
  r.hasContacts = hasContacts_;
  r.hasCavities = hasCavities_;
  r.windows = windows_;
  for (std::size_t b = 0; b < bins; ++b)
    r.y.push_back((static_cast<double>(b) + 0.5) * length_ / static_cast<double>(bins));
  auto reduce = [&](std::vector<double> ProfileWindow::*field, std::vector<double>& mean,
                    std::vector<double>& sem) {
    mean.assign(bins, kNan);
    sem.assign(bins, kNan);
    const double nw = static_cast<double>(windows_.size());
    if (windows_.empty()) return;
    for (std::size_t b = 0; b < bins; ++b) {
      double m = 0.0;
      for (const auto& w : windows_) m += (w.*field)[b];
      m /= nw;
      mean[b] = m;
      if (windows_.size() > 1) {
        double v = 0.0;
        for (const auto& w : windows_) v += ((w.*field)[b] - m) * ((w.*field)[b] - m);
        sem[b] = std::sqrt(v / (nw - 1.0) / nw);
      }
    }
  };
  reduce(&ProfileWindow::vx, r.vx, r.vxSem);
  reduce(&ProfileWindow::localRate, r.localRate, r.localRateSem);
  reduce(&ProfileWindow::density, r.density, r.densitySem);
  reduce(&ProfileWindow::areaFraction, r.areaFraction, r.areaFractionSem);
  reduce(&ProfileWindow::stressXy, r.stressXy, r.stressXySem);
  reduce(&ProfileWindow::normalStress, r.normalStress, r.normalStressSem);
  reduce(&ProfileWindow::z, r.z, r.zSem);
  reduce(&ProfileWindow::cavityFraction, r.cavityFraction, r.cavityFractionSem);
  return r;
}

}  // namespace rheoband::particle
