// The committed default model (models/default.model) against a retraining from the committed
// dataset (models/default_dataset, rendered by `ades train`): training is deterministic, so the
// two must agree. Labelled "slow" (about half a minute of training).
//
// Regenerate both after a change to the detection path, the features or the classifier:
//   build/harness/ades train --out out/train
//   cp out/train/grid+backprop.model models/default.model
//   rm -rf models/default_dataset && cp -r out/train/dataset models/default_dataset
// or, for the model alone from the committed dataset: ADES_REGENERATE_MODEL=1 ctest -R DefaultModel
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>

#include "ades/harness/sign_training.hpp"

namespace fs = std::filesystem;
using ades::pipeline::SignShape;

namespace ades::harness {
namespace {

TEST(DefaultModel, RetrainingTheCommittedDatasetGivesTheCommittedModel) {
  const fs::path dir(ADES_MODEL_DIR);
  const SignDataset d = readSignDataset((dir / "default_dataset").string());
  const ModelSpec spec = parseModelSpec(TrainOptions{}.models.front());
  const pipeline::SignClassificationModel fresh = trainModel(d, spec);
  if (std::getenv("ADES_REGENERATE_MODEL")) {
    saveSignModel(fresh, (dir / "default.model").string());
    GTEST_SKIP() << "wrote " << (dir / "default.model");
  }
  const pipeline::SignClassificationModel committed =
      loadSignModel((dir / "default.model").string());
  EXPECT_EQ(fresh.name(), committed.name());

  std::vector<const SignSample*> held_out;
  for (const auto& s : d.samples)
    if (s.held_out) held_out.push_back(&s);
  ASSERT_GT(held_out.size(), 500u);
  long agree = 0;
  for (const SignSample* s : held_out)
    agree += fresh.classify(s->crop, s->shape).class_id ==
             committed.classify(s->crop, s->shape).class_id;
  // Same data, same seed: identical on this machine kind; a different libm may move a few.
  EXPECT_GE(double(agree) / double(held_out.size()), 0.99);

  const SignEvaluation a = evaluateModel(fresh, held_out);
  const SignEvaluation b = evaluateModel(committed, held_out);
  for (const SignShape shape : {SignShape::kCircle, SignShape::kTriangle}) {
    const double ea = a.acc.totals(shape).errorRate(), eb = b.acc.totals(shape).errorRate();
    EXPECT_NEAR(ea, eb, 0.01) << pipeline::toString(shape);
    // The committed model's held-out error, as the README reports it, within a point.
    EXPECT_LT(eb, shape == SignShape::kCircle ? 0.04 : 0.11) << pipeline::toString(shape);
  }
}

}  // namespace
}  // namespace ades::harness
