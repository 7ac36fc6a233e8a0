#include "frame_source.hpp"

#include "ades/harness/scenario_world.hpp"
#include "timing.hpp"

namespace ades::harness {

FrameSource::FrameSource(const sim::Scenario& scenario, long frames, bool render_ahead)
    : scenario_(scenario), frames_(frames), ahead_(render_ahead) {
  if (!ahead_) {
    world_ = std::make_unique<ScenarioWorld>(scenario_);
    info_ = {static_cast<long>(world_->signs().size()), world_->frameTime(0)};
    return;
  }
  worker_ = std::thread([this] { work(); });
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return ready_; });
  if (error_ && !full_) {
    lock.unlock();
    worker_.join();
    std::rethrow_exception(error_);
  }
}

FrameSource::~FrameSource() {
  if (!worker_.joinable()) return;
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  cv_.notify_all();
  worker_.join();
}

bool FrameSource::produce(SceneFrame& f) {
  if (produced_ >= frames_) return false;
  const long k = produced_;
  auto t = Clock::now();
  if (!world_->advanceTo(k)) return false;
  f.index = k;
  f.pose = world_->egoPose();
  f.vehicles = static_cast<long>(world_->vehicles().size());
  f.camera = world_->camera();
  f.sim_ms = msSince(t);
  t = Clock::now();
  world_->renderColourAndIds(f.bgr, f.ids);  // one pass: the geometry is rasterized once
  f.render_ms = msSince(t);
  t = Clock::now();
  world_->applyEffects(f.bgr);
  f.effects_ms = msSince(t);
  t = Clock::now();
  ground_truth::LaneGroundTruth lanes = ground_truth::computeLaneGroundTruthViews(
      world_->network(), f.camera, f.pose, f.ids, scenario_.markings);
  f.lanes = std::move(lanes.roi);
  f.lanes_full = std::move(lanes.full);
  f.signs = ground_truth::computeSignGroundTruth(world_->signs(), f.camera, f.ids);
  f.ground_truth_ms = msSince(t);
  ++produced_;
  return true;
}

void FrameSource::work() {
  try {
    world_ = std::make_unique<ScenarioWorld>(scenario_);
    info_ = {static_cast<long>(world_->signs().size()), world_->frameTime(0)};
    {
      std::lock_guard<std::mutex> lock(mu_);
      ready_ = true;
    }
    cv_.notify_all();
    SceneFrame f;
    for (;;) {
      const bool more = produce(f);
      std::unique_lock<std::mutex> lock(mu_);
      cv_.wait(lock, [this] { return !full_ || stop_; });
      if (stop_) break;
      if (!more) {
        done_ = true;
        cv_.notify_all();
        break;
      }
      std::swap(slot_, f);  // f gets the caller's last buffers back, to be reused
      full_ = true;
      cv_.notify_all();
    }
  } catch (...) {
    std::lock_guard<std::mutex> lock(mu_);
    error_ = std::current_exception();
    ready_ = true;
    done_ = true;
    cv_.notify_all();
  }
  world_.reset();  // libsumo and the GL context end on the thread that used them
}

bool FrameSource::next(SceneFrame& out) {
  if (!ahead_) return produce(out);
  std::unique_lock<std::mutex> lock(mu_);
  cv_.wait(lock, [this] { return full_ || done_; });
  if (full_) {
    std::swap(out, slot_);  // the caller is done with `out`: its buffers go back
    full_ = false;
    cv_.notify_all();
    return true;
  }
  if (error_) std::rethrow_exception(error_);
  return false;
}

}  // namespace ades::harness
