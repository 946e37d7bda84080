#pragma once
// Sampled scalar observables of a run, in a fixed order of names.
#include <string>
#include <vector>

namespace rheoband::particle {

struct TimeSeries {
  std::vector<std::string> names;
  std::vector<long long> step;
  std::vector<double> time, strain, offset;
  std::vector<std::vector<double>> values;  // values[k][sample] for names[k]

  void setNames(std::vector<std::string> n) {
    names = std::move(n);
    values.assign(names.size(), {});
  }
  std::size_t size() const { return step.size(); }
  std::size_t index(const std::string& name) const {
    for (std::size_t k = 0; k < names.size(); ++k) {
      if (names[k] == name) return k;
    }
    return names.size();
  }
  const std::vector<double>& operator[](const std::string& name) const { return values.at(index(name)); }
};

}  // namespace rheoband::particle
