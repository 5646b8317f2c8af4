// The real footprint datasets in ../shared/data, each with the options it needs (heights, layer, selection): one
// list for the tests and the benchmark.
#pragma once

#include <string>
#include <vector>

#include "core/params.h"

namespace citymorph::check {

struct Dataset {
  std::string name;                 // its folder in the shared data
  std::vector<std::string> inputs;  // paths relative to the shared data folder
  Params params;
};

const std::vector<Dataset>& shared_datasets();
const Dataset& shared_dataset(const std::string& name);  // throws std::out_of_range for an unknown name

// The shared data folder: $CITYMORPH_SHARED_DATA when set, else the folder beside the repository.
std::string shared_data_dir();

// Every input of the named datasets, relative to the shared data folder.
std::vector<std::string> dataset_inputs(const std::vector<std::string>& names);

// The dataset's input paths in the shared data folder.
std::vector<std::string> dataset_paths(const Dataset& d);

}  // namespace citymorph::check
