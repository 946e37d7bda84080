#pragma once
// summary.json: the small file beside every result that scripts and tests read.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "particle/block_average.hpp"

namespace rheoband::coupling {

using Json = nlohmann::ordered_json;

// {"mean": m, "sem": s}; non-finite values become null so the file stays valid JSON.
Json meanSem(double mean, double sem);

// Mean over independent runs (seeds) of {"mean", "sem"} values. Its error is the larger of the
// seed-to-seed standard error and the combined errors of the runs: a few runs of a small or
// slowly evolving system scatter more from seed to seed than their block errors say, and one
// run has no seed-to-seed error. Values without a mean are left out; none at all gives nulls.
Json combineSeeds(const std::vector<Json>& values);
// The same rule on typed values (entries with a non-finite mean are left out, a non-finite sem
// counts as 0; none left gives NaN, NaN).
particle::MeanSem combineSeedValues(const std::vector<particle::MeanSem>& values);

// Creates DIR if needed and writes DIR/NAME through a temporary file, synced and renamed, so a
// reader never sees half a file. A write error is one line naming the path and the reason.
void writeJsonFile(const std::string& dir, const Json& content,
                   const std::string& name = "summary.json");
Json readJsonFile(const std::string& path);  // clear one-line error when missing or corrupt

}  // namespace rheoband::coupling
