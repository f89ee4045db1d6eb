// IncrementalGP's background rebuild (incremental_gp.h, "Bounded rebuild").
//
// Timeline of one rebuild, for lag L:
//   update t        the update asks for a rebuild: copy the n points, start
//                   the worker (fit of a fresh model of them), return;
//   t+1 .. t+L-1    each update is applied to the live model and logged; the
//                   worker, once fitted, replays the logged operations on the
//                   fresh model in order as they arrive;
//   t+L             before it changes anything, the log is closed, the fresh
//                   model taken and its factorisation swapped in; then the
//                   update is applied to it. When the worker has fitted and
//                   applied every logged operation (the usual case: it idles
//                   on the log), the fresh model is taken under the log's lock
//                   at once, without waiting for the worker thread to wake up
//                   and end; otherwise the update waits for it (the worker is
//                   late: refactor_wait_seconds()). The factorisation the live
//                   model gives up stays in the job and is freed by the next
//                   rebuild's worker, off the caller's thread.
// The control thread's cost per update is its own update plus an O(D + M)
// log entry: the replay (one O(N²) update per logged operation, which on the
// control thread tripled the cost of L updates) runs on the worker. The
// swap point depends only on the update count, and the fresh model sees
// the same operations in the same order whatever the worker's speed, so a
// seeded run gives the same numbers on any machine.
#include "incremental_gp_background.h"

#include <chrono>
#include <stdexcept>
#include <utility>

#include "myoctl/core/timer.h"

namespace myoctl::gp {

IncrementalGP::RefactorJob::RefactorJob(const Kernel& k, const IncrementalGPConfig& live, Index n_inputs)
    : kernel(k.clone()),
      fresh_settings(live),
      X(live.max_points, n_inputs),
      Y(live.max_points, live.n_outputs),
      ring(static_cast<std::size_t>(live.refactor_lag + 2)) {
  // The fresh model never rebuilds itself: it is a rebuild.
  fresh_settings.refactor_every = 0;
  fresh_settings.refactor_lag = 0;
  for (Op& op : ring) {
    op.x.resize(n_inputs);
    op.y.resize(live.n_outputs);
  }
}

IncrementalGP::~IncrementalGP() { cancel_background_refactor(); }

bool IncrementalGP::refactor_pending() const { return job_ != nullptr && job_->active; }

void IncrementalGP::start_background_refactor() {
  RefactorJob& job = *job_;
  // The last worker ends once it sees its log closed at the swap, usually
  // long before (a drift check may ask for a rebuild a few updates after a
  // swap, or the worker thread may not have run since: then this waits for
  // its last instructions). It must have ended before the flags below are
  // reset, or it would see its log open again and wait on it for ever. Its
  // error, if any, was rethrown at the swap; a result already adopted has
  // none.
  if (job.result.valid()) job.result.wait();
  const Index n = n_;
  job.n = n;
  job.X.topRows(n) = X_.topRows(n);
  job.Y.topRows(n) = Y_.topRows(n);
  {
    std::lock_guard<std::mutex> lock(job.mu);
    job.head = job.count = 0;
    job.closing = job.discard = job.fitted = false;
  }
  job.age = 0;
  // The worker reads the job's kernel, settings and copies, which the
  // caller's thread does not touch until it has taken the result, and the
  // log and `fresh` under the job's lock.
  RefactorJob* j = &job;
  job.result = std::async(std::launch::async, [j] { j->build_and_replay(); });
  job.active = true;
}

void IncrementalGP::RefactorJob::build_and_replay() {
  fresh.reset();  // the factorisation given up at the last swap
  auto model = std::make_unique<IncrementalGP>(*kernel, fresh_settings);
  model->drift_control_ = false;
  model->fit(X.topRows(n), Y.topRows(n));
  {
    std::lock_guard<std::mutex> lock(mu);
    fresh = std::move(model);
    fitted = true;
  }
  for (;;) {
    std::unique_lock<std::mutex> lock(mu);
    logged.wait(lock, [this] { return count > 0 || closing; });
    if (count == 0 || discard) return;  // closing with all applied, or not wanted
    const Op& op = ring[head];
    lock.unlock();
    // The fresh model's positions follow the live model's (each operation
    // moves rows the same way); its slots need not, so address by position.
    switch (op.kind) {
      case kAdd: fresh->add(op.x, op.y); break;
      case kReplace: fresh->replace(fresh->slot_at(op.position), op.x, op.y); break;
      default: fresh->remove(fresh->slot_at(op.position)); break;
    }
    lock.lock();
    head = (head + 1) % ring.size();
    --count;
  }
}

void IncrementalGP::log_for_background(int kind, Index position, const VectorRef& x, const VectorRef& y) {
  RefactorJob& job = *job_;
  {
    std::lock_guard<std::mutex> lock(job.mu);
    if (job.count == job.ring.size()) {
      // The schedule logs at most `lag` entries per rebuild (file comment).
      throw std::logic_error("IncrementalGP: background rebuild log overflow");
    }
    RefactorJob::Op& op = job.ring[(job.head + job.count) % job.ring.size()];
    op.kind = kind;
    op.position = position;
    if (kind != RefactorJob::kRemove) {
      op.x = x;
      op.y = y;
    }
    ++job.count;
  }
  job.logged.notify_one();
}

void IncrementalGP::finish_background_refactor_if_due() {
  if (!refactor_pending()) return;
  RefactorJob& job = *job_;
  if (job.age + 1 < settings_.refactor_lag) return;  // this is not yet the lag-th update
  // When the worker has fitted and applied every logged operation it is idle
  // on the log (or about to be) and touches `fresh` no more once the log is
  // closed: the fresh model is taken now, without waiting for its thread to
  // wake up and end. Otherwise the worker finishes the log, then ends.
  if (!close_background_log(false)) {
    // Waiting happens only when the updates come faster than real time (a
    // simulation run flat out) or the machine is overloaded: timed apart.
    Timer wait;
    job.result.wait();
    refactor_wait_seconds_ += wait.seconds();
    try {
      job.result.get();  // rethrows the worker's error (K_y not positive definite)
    } catch (...) {
      job.active = false;
      throw;
    }
  }
  adopt_factorisation(*job.fresh);
  job.active = false;
  // This update, applied next, is the rebuild's lag-th: it runs no drift check
  // (as when the swap came at its end), so the checks see the same rows.
  swapped_ = true;
}

bool IncrementalGP::close_background_log(bool discard) {
  RefactorJob& job = *job_;
  bool caught_up;
  {
    std::lock_guard<std::mutex> lock(job.mu);
    caught_up = job.fitted && job.count == 0;
    job.closing = true;
    job.discard = discard;
  }
  job.logged.notify_one();
  return caught_up;
}

void IncrementalGP::adopt_factorisation(IncrementalGP& fresh) {
  // The fresh model holds the live model's points in position order, with
  // the same values: only the factorisation moves (O(1) swaps).
  std::swap(S_, fresh.S_);
  alpha_.swap(fresh.alpha_);
  beta_.swap(fresh.beta_);
  qdiag_.swap(fresh.qdiag_);
  U_.swap(fresh.U_);
  pending_ = fresh.pending_;
  updates_since_refactor_ = fresh.updates_since_refactor_;  // the replayed updates
  ++n_refactors_;
  set_check_baseline();
}

void IncrementalGP::cancel_background_refactor() {
  if (!refactor_pending()) return;
  RefactorJob& job = *job_;
  if (job.result.valid()) {
    close_background_log(true);
    job.result.wait();
    try {
      job.result.get();
    } catch (...) {  // a failed rebuild that is no longer wanted
    }
  }
  job.fresh.reset();
  job.active = false;
}

}  // namespace myoctl::gp
