#include "tools/check/survey_truth.h"

#include <fstream>
#include <sstream>

namespace citymorph::check {

std::map<long long, SurveyTruth> read_survey_truth(const std::string& csv) {
  std::map<long long, SurveyTruth> out;
  std::ifstream in(csv);
  std::string line;
  std::getline(in, line);  // the header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string fid, height, ground, pitched;
    std::getline(ss, fid, ','), std::getline(ss, height, ','), std::getline(ss, ground, ',');
    std::getline(ss, pitched, ',');
    out[std::stoll(fid)] = {std::stod(height), std::stod(ground), std::stoi(pitched) == 1};
  }
  return out;
}

}  // namespace citymorph::check
