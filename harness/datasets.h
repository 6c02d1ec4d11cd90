// The real volumes of ../shared/data (see its README) and their suggested
// isovalues: the set every equivalence test and benchmark suite runs over.
#pragma once

#include <string>
#include <vector>

namespace oct {

struct DatasetIso {
    const char* file;
    float iso;
};

inline const std::vector<DatasetIso>& sharedDatasets() {
    static const std::vector<DatasetIso> k = {
        {"bucky.nrrd", 128},  {"tooth.nrrd", 160},   {"engine.nrrd", 80},     {"bonsai.nrrd", 40},
        {"aneurism.nrrd", 80}, {"headsq.nrrd", 500},  {"headsq.nrrd", 1150},   {"cranium.nrrd", 226},
        {"cranium.nrrd", -142}, {"stent.nrrd", 300},  {"brain1.nrrd", 1000},
    };
    return k;
}

}  // namespace oct
