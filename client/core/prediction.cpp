#include "client/core/prediction.hpp"

#include <algorithm>

#include <glm/geometric.hpp>

#include "common/sim/movement_step.hpp"

namespace howl {
namespace {

constexpr size_t kMaxPending = 128;  // unacknowledged inputs kept (about 2 s at 60 Hz)

}  // namespace

void Prediction::Predict(const InputCmd& cmd) {
  previous_ = state_;
  if (has_start_) StepPlayer(*world_, params_, cmd, &state_);
  pending_.push_back({cmd, state_, has_start_});
  while (pending_.size() > kMaxPending)
    pending_.pop_front();
}

void Prediction::Reconcile(const MoveState& server_state, uint32_t last_input) {
  while (!pending_.empty() && pending_.front().cmd.sequence < last_input)
    pending_.pop_front();
  if (!pending_.empty() && pending_.front().cmd.sequence == last_input) {
    if (pending_.front().predicted) {
      const float error_m = glm::length(pending_.front().after.position - server_state.position);
      ++stats_.reconciliations;
      stats_.error_sum_m += error_m;
      stats_.error_max_m = std::max<double>(stats_.error_max_m, error_m);
    }
    pending_.pop_front();
  }
  state_ = server_state;
  previous_ = server_state;
  for (Pending& p : pending_) {
    previous_ = state_;
    StepPlayer(*world_, params_, p.cmd, &state_);
    p.after = state_;
    p.predicted = true;
  }
  has_start_ = true;
}

void Prediction::Recent(size_t count, std::vector<InputCmd>* out) const {
  out->clear();
  const size_t n = std::min(pending_.size(), count);
  for (size_t i = pending_.size() - n; i < pending_.size(); ++i)
    out->push_back(pending_[i].cmd);
}

}  // namespace howl
