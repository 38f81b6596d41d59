#include "server/prompt_watch.h"

namespace kenning::server {

PromptWatch::Ticket::~Ticket() { watch_->Forget(id_); }

std::unique_ptr<PromptWatch::Ticket> PromptWatch::Watch(int64_t prompt_id) {
  std::lock_guard<std::mutex> lock(mu_);
  Slot& slot = slots_[prompt_id];
  ++slot.waiters;
  ++waiters_;
  return std::unique_ptr<Ticket>(new Ticket(this, prompt_id, slot.changes));
}

bool PromptWatch::Wait(Ticket& ticket, Clock::time_point until) {
  std::unique_lock<std::mutex> lock(mu_);
  Slot& slot = slots_[ticket.id_];  // present: the ticket keeps it
  slot.cv.wait_until(lock, until, [&] { return closed_ || slot.changes != ticket.seen_; });
  if (slot.changes == ticket.seen_) return false;
  ticket.seen_ = slot.changes;
  return true;
}

void PromptWatch::Notify(int64_t prompt_id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = slots_.find(prompt_id);
  if (it == slots_.end()) return;
  ++it->second.changes;
  it->second.cv.notify_all();
}

void PromptWatch::Close() {
  std::lock_guard<std::mutex> lock(mu_);
  closed_ = true;
  for (auto& [id, slot] : slots_) slot.cv.notify_all();
}

bool PromptWatch::closed() const {
  std::lock_guard<std::mutex> lock(mu_);
  return closed_;
}

size_t PromptWatch::waiters() const {
  std::lock_guard<std::mutex> lock(mu_);
  return waiters_;
}

void PromptWatch::Forget(int64_t id) {
  std::lock_guard<std::mutex> lock(mu_);
  auto it = slots_.find(id);
  if (it == slots_.end()) return;
  --waiters_;
  if (--it->second.waiters == 0) slots_.erase(it);
}

}  // namespace kenning::server
