// IncrementalGP's background rebuild (incremental_gp.h, "Bounded rebuild").
//
// Timeline of one rebuild, for lag L (all on the caller's thread except the
// fit):
//   update t        the update asks for a rebuild: copy the n points, start
//                   the worker (fit of a fresh model of them), return;
//   t+1 .. t+L      each update is applied to the live model and logged;
//   t+L             the fresh model is taken (waiting if the worker is late);
//   t+L .. t+2L     each update is applied and logged, and two logged
//                   operations are replayed on the fresh model;
//   log empty       the fresh factorisation is swapped in.
// The swap point depends only on the update count, never on the worker's
// speed, so a seeded run gives the same numbers on any machine.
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
  const Index n = n_;
  job.n = n;
  job.X.topRows(n) = X_.topRows(n);
  job.Y.topRows(n) = Y_.topRows(n);
  job.head = job.count = 0;
  job.age = 0;
  job.fresh.reset();
  // The worker reads only the job's kernel, settings and copies, which the
  // caller's thread does not touch until it has taken the result.
  RefactorJob* j = &job;
  job.result = std::async(std::launch::async, [j] {
    auto fresh = std::make_unique<IncrementalGP>(*j->kernel, j->fresh_settings);
    fresh->drift_control_ = false;
    fresh->fit(j->X.topRows(j->n), j->Y.topRows(j->n));
    return fresh;
  });
  job.active = true;
}

void IncrementalGP::log_for_background(int kind, Index position, const VectorRef& x, const VectorRef& y) {
  RefactorJob& job = *job_;
  if (job.count == job.ring.size()) {
    // The schedule keeps at most `lag` entries (file comment).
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

void IncrementalGP::advance_background_refactor() {
  RefactorJob& job = *job_;
  if (!job.fresh) {
    if (++job.age < settings_.refactor_lag) return;
    // Waiting happens only when the updates come faster than real time (a
    // simulation run flat out) or the machine is overloaded: timed apart.
    const bool ready = job.result.wait_for(std::chrono::seconds(0)) == std::future_status::ready;
    Timer wait;
    try {
      job.fresh = job.result.get();  // rethrows the worker's error (K_y not positive definite)
    } catch (...) {
      job.active = false;
      throw;
    }
    if (!ready) refactor_wait_seconds_ += wait.seconds();
  }
  IncrementalGP& fresh = *job.fresh;
  for (int replayed = 0; replayed < 2 && job.count > 0; ++replayed) {
    const RefactorJob::Op& op = job.ring[job.head];
    // The fresh model's positions follow the live model's (each operation
    // moves rows the same way); its slots need not, so address by position.
    switch (op.kind) {
      case RefactorJob::kAdd: fresh.add(op.x, op.y); break;
      case RefactorJob::kReplace: fresh.replace(fresh.slot_at(op.position), op.x, op.y); break;
      default: fresh.remove(fresh.slot_at(op.position)); break;
    }
    job.head = (job.head + 1) % job.ring.size();
    --job.count;
  }
  if (job.count > 0) return;
  adopt_factorisation(fresh);
  job.fresh.reset();
  job.active = false;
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
