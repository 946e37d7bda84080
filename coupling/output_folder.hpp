#pragma once
// An output folder holds a complete result or none. OutputFolder creates --out, locks it against a
// second run (a lock file with the owner's process id, held with flock, so the lock of a process
// that died, even by kill -9, is stale and taken over), and stages every result file under a
// temporary name (NAME.partial, synced to the disk) until commit() renames them all over the
// finished ones. A run that fails never commits: the previous result stays byte for byte, and
// partialNote() tells the user where the failed run's files are.
//
// Commands whose result is a tree (a folder per run, checkpoints for resuming) run in a staging
// folder instead, DIR/run.partial (stage()), and commitStage() moves each of its entries over
// DIR's. The staging folder outlives a failed or interrupted run, so the rerun resumes from its
// checkpoints; a new staging folder starts from the previous result, hard-linked (every file
// rheoband writes is replaced by a rename, never rewritten in place, so the links never change
// the previous result).
#include <string>
#include <vector>

#include "coupling/summary.hpp"

namespace rheoband::coupling {

class OutputFolder {
 public:
  // Creates and locks DIR. `results` are the names the command writes there; `inputs` the files it
  // reads. Throws std::invalid_argument (one line naming DIR) when DIR is a file or cannot be
  // created or written, when another live process holds its lock, or when an input is one of the
  // results (a scene file named summary.json inside --out). Removes NAME.partial and NAME.tmp left
  // in DIR by earlier runs.
  OutputFolder(std::string dir, std::vector<std::string> results, const std::vector<std::string>& inputs = {});
  ~OutputFolder();  // releases the lock
  OutputFolder(const OutputFolder&) = delete;
  OutputFolder& operator=(const OutputFolder&) = delete;

  const std::string& dir() const { return dir_; }
  std::string path(const std::string& name) const;     // DIR/NAME: the finished result
  std::string partial(const std::string& name) const;  // DIR/NAME.partial: where a run writes it
  void writeJson(const std::string& name, const Json& content);  // to partial(name), synced
  // Renames partial(name) over path(name) for each name in `results` that was staged, in the
  // order given at construction (summary.json last, so it marks a complete result).
  void commit();
  // "partial output in DIR/a.partial, DIR/b.partial; the previous result in DIR is unchanged"
  std::string partialNote() const;

  // DIR/run.partial: created if absent, from the previous result's .json, .h5 and .bin files
  // (hard links) unless `fresh`; with `fresh` an existing one is emptied first.
  std::string stage(bool fresh);
  // Moves every entry of the staging folder over the entry of the same name in DIR (each by an
  // atomic exchange of names; summary.json last, after the previous summary.json is put aside, so
  // an interrupted commit leaves no summary.json and so no result), then removes the staging folder.
  void commitStage();
  // The staging folder's path (whether or not it exists).
  std::string stagingPath() const;

 private:
  std::string prepareStage(bool fresh);
  std::string dir_;
  std::vector<std::string> results_;
  int lockFd_ = -1;
  std::string lockPath_;
};

}  // namespace rheoband::coupling
