#pragma once
// The paper's claims as checks over the finished runs of the paper-parameter campaign
// (paper_campaign.hpp). Each check is a function of typed run results: it names the claim, the
// paper's number, its pass criterion, and gives a verdict once all its runs are finished
// ("pending: k of n runs" before).
#include <string>
#include <vector>

#include "coupling/paper_campaign.hpp"
#include "coupling/summary.hpp"

namespace rheoband::coupling {

enum class Verdict { Pass, Fail, Pending };

struct PaperCheck {
  std::string name;
  std::string claim;
  Json paper;
  std::string criterion;
  Json measured;
  Verdict verdict = Verdict::Pending;
  int runsFinished = 0;
  int runsPlanned = 0;
  // Keys of the finished runs it reads whose stress drifts over the measurement window (the
  // steady-state judgement of steady_state.hpp): their means are reported, and flagged here.
  Json notStationary = Json::array();
};

Json paperCheckJson(const PaperCheck& check);
const char* verdictName(Verdict v);  // "pass", "fail", "pending"

// The paper's numbers the checks use.
inline constexpr double kPaperPhiJ = 0.8430;
inline constexpr double kPaperZeta0 = 3.78;
inline constexpr double kPaperAlpha = 1.04;
inline constexpr double kPaperBeta = 2.1;

PaperCheck checkPaperBagnold(const CampaignData& data);
PaperCheck checkYieldBelowPhiJ(const CampaignData& data);
PaperCheck checkIsostaticZ(const CampaignData& data);
PaperCheck checkEnergyU2z(const CampaignData& data);
PaperCheck checkPaperNegativePressure(const CampaignData& data);
PaperCheck checkPaperNonMonotonic(const CampaignData& data);
PaperCheck checkMuPeak(const CampaignData& data);
PaperCheck checkPaperTauACollapse(const CampaignData& data);
PaperCheck checkPaperJamming(const CampaignData& data);
PaperCheck checkLowRatePlateau(const CampaignData& data);

// All of them, in the order above.
std::vector<PaperCheck> runPaperChecks(const CampaignData& data);

// The flow-curve helpers the checks share (exposed for their tests).
struct CurveSample {
  double rate = 0.0;
  MeasuredValue value;
};
// Index of the lowest mean, and its depth: the smaller of the margins (in combined sem) by which
// it lies below the highest value at a lower and at a higher rate; <= 0 when the lowest value is
// at an end.
struct CurveMinimum {
  std::size_t index = 0;
  double depthSigmas = 0.0;
};
CurveMinimum curveMinimum(const std::vector<CurveSample>& curve);

}  // namespace rheoband::coupling
