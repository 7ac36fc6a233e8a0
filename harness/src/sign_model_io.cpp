// Model files: the bytes come from pipeline::SignClassificationModel; this is only the file I/O.
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ades/harness/sign_training.hpp"
#include "atomic_write.hpp"

namespace fs = std::filesystem;

namespace ades::harness {

void saveSignModel(const pipeline::SignClassificationModel& model, const std::string& path) {
  const fs::path p(path);
  if (p.has_parent_path()) fs::create_directories(p.parent_path());
  writeFileAtomically(p, model.serialize());
}

pipeline::SignClassificationModel loadSignModel(const std::string& path,
                                                const pipeline::SignFeatureParams* expected) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw pipeline::ModelFormatError(path + ": cannot open the model file");
  std::ostringstream bytes;
  bytes << f.rdbuf();
  if (f.bad()) throw pipeline::ModelFormatError(path + ": cannot read the model file");
  return pipeline::SignClassificationModel::deserialize(bytes.str(), path, expected);
}

}  // namespace ades::harness
